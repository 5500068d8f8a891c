// HandLandmarks and its TFLite reader: the reader's errors on what is not a model (also truncated and corrupted
// copies of a real one: an error, never a crash), the features' invariance to the hand's position, size and
// rotation, and MediaPipe's model through the reader on real photos (the fingers a simple rule reads off its
// landmarks). The model is fetched by tools/fetch_models.sh; without it (or ../shared) those tests skip, saying so.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hand_landmarks_node.hpp"
#include "io_env.hpp"
#include "node_runner.hpp"
#include "tflite_net.hpp"
#include "tflite_writer.hpp"

using namespace gf;
using namespace gf::robust;
using gf::testing::NodeRunner;

namespace {

const std::string kModels = std::string(GF_SOURCE_DIR) + "/third_party/mediapipe-hands/";
const std::string kLite = kModels + "hand_landmark_lite.tflite";

bool have_model() { return std::filesystem::exists(kLite); }
#define NEEDS_MODEL()                                                                                                   \
  if (!have_model()) GTEST_SKIP() << kLite << " is absent: bash tools/fetch_models.sh fetches it (npm @mediapipe/hands)"

// Fingers a rule reads off 21 landmarks (image px): a finger is up when its tip is farther from the wrist than its
// middle joint (by a tenth); the thumb when its tip is farther from the little finger's base than its last joint and
// away from the index finger's base.
int raised(const std::vector<cv::Point2f>& p) {
  auto d = [&](int a, int b) { return std::hypot(p[a].x - p[b].x, p[a].y - p[b].y); };
  int n = 0;
  for (int tip : {8, 12, 16, 20}) n += d(tip, 0) > 1.1 * d(tip - 2, 0);
  n += d(4, 17) > 1.05 * d(3, 17) && d(4, 5) > 0.9 * d(2, 5);
  return n;
}

}  // namespace

TEST(TfliteReader, RefusesWhatIsNotAModelWithTheFileAndTheReason) {
  TfliteNet net;
  std::string err;
  EXPECT_FALSE(load_tflite("/nonexistent/model.tflite", net, err));
  EXPECT_EQ(err, "/nonexistent/model.tflite: cannot open the file");
  const std::string text = "name: not a model\nnodes: []\n";
  EXPECT_FALSE(load_tflite_bytes({text.begin(), text.end()}, "p.yaml", net, err));
  EXPECT_EQ(err, "p.yaml: not a TFLite model (no \"TFL3\" identifier at byte 4)");
  // The identifier, then a root offset past the end.
  std::vector<unsigned char> b{0xf0, 0xff, 0, 0, 'T', 'F', 'L', '3', 0, 0, 0, 0};
  EXPECT_FALSE(load_tflite_bytes(b, "m.tflite", net, err));
  EXPECT_EQ(err, "m.tflite: an offset at byte 0 points past the end (truncated?)");
  // A root table whose vtable offset points before the file.
  b = {8, 0, 0, 0, 'T', 'F', 'L', '3', 0x40, 0, 0, 0};
  EXPECT_FALSE(load_tflite_bytes(b, "m.tflite", net, err));
  EXPECT_EQ(err, "m.tflite: a table at byte 8 has no vtable");
}

namespace {
// The TF convolution (cross-correlation, zero padding), by plain OpenCV: filter2D per input and output channel,
// summed, plus the bias; SAME padding centres the 3 x 3 kernel, VALID keeps the inner part.
cv::Mat reference_conv(const cv::Mat& img /*CV_32FC3*/, const cv::Mat& w /*O x 3 x 3 x C*/, const cv::Mat& bias, int o, bool valid) {
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  cv::Mat sum(img.size(), CV_32F, cv::Scalar(bias.at<float>(o)));
  for (int i = 0; i < img.channels(); ++i) {
    cv::Mat k(3, 3, CV_32F);
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) k.at<float>(y, x) = w.at<float>(std::vector<int>{o, y, x, i}.data());
    cv::Mat r;
    cv::filter2D(ch[static_cast<std::size_t>(i)], r, CV_32F, k, {-1, -1}, 0, cv::BORDER_CONSTANT);
    sum += r;
  }
  return valid ? sum(cv::Rect(1, 1, img.cols - 2, img.rows - 2)).clone() : sum;
}
}  // namespace

TEST(TfliteReader, AConvolutionItBuildsMatchesOpenCVsFilter2D) {
  // A 3 x 3 convolution of an 8 x 10 x 3 image to 2 channels, written as a TFLite file here, read back, run on
  // OpenCV's dnn: against filter2D per channel, with SAME and VALID padding, float32 weights and float16 ones behind
  // a DEQUANTIZE (as MediaPipe's files keep them), and a fused RELU6.
  cv::RNG rng(5);
  cv::Mat img(8, 10, CV_32FC3);
  rng.fill(img, cv::RNG::UNIFORM, -1, 1);
  const int sz[] = {2, 3, 3, 3};
  cv::Mat w(4, sz, CV_32F), bias(1, 2, CV_32F);
  rng.fill(w, cv::RNG::UNIFORM, -1, 1);
  bias.at<float>(0) = 0.25f;
  bias.at<float>(1) = -0.5f;
  cv::Mat w16;  // the values float16 can hold, for the DEQUANTIZE case
  w.convertTo(w16, CV_16F);
  cv::Mat wr;
  w16.convertTo(wr, CV_32F);
  for (bool fp16 : {false, true})
    for (int padding : {0, 1})
      for (int act : {0, 3}) {
        SCOPED_TRACE("fp16 " + std::to_string(fp16) + ", padding " + std::to_string(padding) + ", activation " + std::to_string(act));
        const auto bytes = gf::test::tflite::conv_model(8, 10, 3, fp16 ? wr : w, bias, 1, padding, act, fp16);
        TfliteNet net;
        std::string err;
        ASSERT_TRUE(load_tflite_bytes(bytes, "conv.tflite", net, err)) << err;
        EXPECT_EQ(net.operators, fp16 ? 2 : 1);
        net.net.setInput(cv::dnn::blobFromImage(img, 1.0, {}, {}, false, false));
        std::vector<cv::Mat> out;
        net.net.forward(out, net.output_layers);
        ASSERT_EQ(out.size(), 1u);
        ASSERT_EQ(out[0].dims, 4);
        ASSERT_EQ(out[0].size[1], 2);
        for (int o = 0; o < 2; ++o) {
          cv::Mat want = reference_conv(img, fp16 ? wr : w, bias, o, padding == 1);
          if (act == 3) want = cv::min(cv::max(want, 0), 6);
          const cv::Mat got(out[0].size[2], out[0].size[3], CV_32F, out[0].ptr<float>(0, o));
          ASSERT_EQ(got.size(), want.size());
          EXPECT_LT(cv::norm(got, want, cv::NORM_INF), 1e-4) << "channel " << o;
        }
      }
  // Stride 2 with SAME padding pads TF's way (the extra row and column at the bottom and right): output (y, x) is
  // the kernel centred on input (2y + 1, 2x + 1).
  {
    const auto bytes = gf::test::tflite::conv_model(8, 10, 3, w, bias, 2, 0, 0, false);
    TfliteNet net;
    std::string err;
    ASSERT_TRUE(load_tflite_bytes(bytes, "stride2.tflite", net, err)) << err;
    net.net.setInput(cv::dnn::blobFromImage(img, 1.0, {}, {}, false, false));
    std::vector<cv::Mat> out;
    net.net.forward(out, net.output_layers);
    ASSERT_EQ(out[0].size[2], 4);
    ASSERT_EQ(out[0].size[3], 5);
    for (int o = 0; o < 2; ++o) {
      const cv::Mat full = reference_conv(img, w, bias, o, false);
      const cv::Mat got(4, 5, CV_32F, out[0].ptr<float>(0, o));
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 5; ++x) EXPECT_NEAR(got.at<float>(y, x), full.at<float>(2 * y + 1, 2 * x + 1), 1e-4) << o << " " << y << " " << x;
    }
  }
  // Found by fuzzing (fuzz_tflite): a DEQUANTIZE whose output claims more values than its input holds made the
  // weights' reordering read past them. Refused now.
  {
    const auto bytes = gf::test::tflite::conv_model(8, 10, 3, wr, bias, 1, 0, 0, true, {2, 3, 3, 9});
    TfliteNet net;
    std::string err;
    EXPECT_FALSE(load_tflite_bytes(bytes, "dq.tflite", net, err));
    EXPECT_EQ(err, "dq.tflite: operator 1 (CONV_2D)'s weights (tensor 'weights_f32') has 162 values in its shape but 54 from its DEQUANTIZE");
  }
  // A stride of 0 would divide by zero in the network: refused by name.
  const auto zero = gf::test::tflite::conv_model(8, 10, 3, w, bias, 0, 0, 0, false);
  TfliteNet net;
  std::string err;
  EXPECT_FALSE(load_tflite_bytes(zero, "stride0.tflite", net, err));
  EXPECT_EQ(err, "stride0.tflite: operator 0 (CONV_2D): option 1 is 0 (1..64 is built)");
}

TEST(TfliteReader, ReadsTheLandmarkModelAndNamesAnOperatorItDoesNotBuild) {
  NEEDS_MODEL();
  TfliteNet net;
  std::string err;
  ASSERT_TRUE(load_tflite(kLite, net, err)) << err;
  EXPECT_EQ(net.input.shape, (std::vector<int>{1, 224, 224, 3}));
  EXPECT_EQ(net.operators, 167);
  ASSERT_EQ(net.outputs.size(), 4u);
  std::vector<int> sizes;
  for (auto& o : net.outputs) {
    int n = 1;
    for (int d : o.shape) n *= d;
    sizes.push_back(n);
  }
  EXPECT_EQ(sizes, (std::vector<int>{63, 1, 1, 63}));
  // The palm detector of the same package needs operators the reader does not build: the first is named.
  EXPECT_FALSE(load_tflite(kModels + "palm_detection_lite.tflite", net, err));
  EXPECT_NE(err.find("palm_detection_lite.tflite: operator "), std::string::npos) << err;
  EXPECT_NE(err.find(" is not one of the operators this reader builds (docs/robust.md)"), std::string::npos) << err;
}

TEST(TfliteReader, TruncatedAndCorruptedCopiesGiveAnErrorNeverACrash) {
  NEEDS_MODEL();
  const std::string file = test::read_file(kLite);
  const std::vector<unsigned char> whole(file.begin(), file.end());
  ASSERT_GT(whole.size(), 100000u);
  TfliteNet net;
  std::string err;
  // Cut anywhere: the tables at the front point at data further on.
  for (int k = 1; k < 40; ++k) {
    const std::vector<unsigned char> cut(whole.begin(), whole.begin() + static_cast<long>(whole.size() * k / 40));
    err.clear();
    EXPECT_FALSE(load_tflite_bytes(cut, "cut.tflite", net, err)) << "cut at " << cut.size();
    EXPECT_EQ(err.rfind("cut.tflite: ", 0), 0u) << err;
  }
  // Bytes changed at random in the tables (the first 16 KB and the last 16 KB, where the flatbuffer keeps its
  // vtables and vectors): either a network or an error, and no read out of bounds (ASan runs this suite).
  std::mt19937 rng(7);
  int refused = 0;
  for (int k = 0; k < 60; ++k) {
    std::vector<unsigned char> b = whole;
    for (int j = 0; j < 4; ++j) {
      const std::size_t region = rng() % 2 ? 0 : b.size() - 16384;
      b[region + rng() % 16384] = static_cast<unsigned char>(rng());
    }
    TfliteNet n;
    err.clear();
    if (!load_tflite_bytes(b, "flip.tflite", n, err)) {
      ++refused;
      EXPECT_EQ(err.rfind("flip.tflite: ", 0), 0u) << err;
    }
  }
  std::cout << "corrupted copies: " << refused << " of 60 refused, the rest built\n";
}

TEST(HandLandmarks, FeaturesDoNotChangeWithTheHandsPositionSizeAndInPlaneRotation) {
  // 21 points of a made-up hand; the same moved by (40, -25), turned by 35 degrees about a point and scaled by 1.7.
  std::vector<cv::Point3f> a, b;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-30, 30);
  for (int i = 0; i < 21; ++i) a.emplace_back(100 + u(rng), 120 + u(rng) + (i == 9 ? -40.f : 0.f), u(rng) / 10);
  const double t = 35 * 3.14159265358979323846 / 180, s = 1.7;
  for (auto& p : a)
    b.emplace_back(static_cast<float>(s * (std::cos(t) * (p.x - 90) - std::sin(t) * (p.y - 110)) + 90 + 40),
                   static_cast<float>(s * (std::sin(t) * (p.x - 90) + std::cos(t) * (p.y - 110)) + 110 - 25),
                   static_cast<float>(s * p.z));
  const Features fa = landmark_features(a, 0.9, 0.2), fb = landmark_features(b, 0.9, 0.2);
  ASSERT_EQ(fa.values.size(), 62u);
  EXPECT_EQ(fa.names.front(), "lm1_x");
  EXPECT_EQ(fa.names[59], "lm20_z");
  EXPECT_EQ(fa.names.back(), "handedness");
  ASSERT_EQ(fa.values.size(), fb.values.size());
  for (std::size_t i = 0; i < fa.values.size(); ++i) EXPECT_NEAR(fa.values[i], fb.values[i], 1e-4) << fa.names[i];
  // The middle finger's base is (0, 1) in the hand's frame, by construction.
  EXPECT_NEAR(fa.values[8 * 3 + 0], 0.0, 1e-6);
  EXPECT_NEAR(fa.values[8 * 3 + 1], 1.0, 1e-6);
  ASSERT_EQ(fa.points.size(), 21u);
  // Wrist and middle finger's base in one place: no frame, no features.
  std::vector<cv::Point3f> flat(21, cv::Point3f(5, 5, 0));
  EXPECT_TRUE(landmark_features(flat, 0.9, 0.5).values.empty());
}

TEST(HandLandmarks, GoldenErrorsOfItsParams) {
  test::load_plugins();
  NodeRunner missing("HandLandmarks", "{model: /nonexistent/hand.tflite}");
  EXPECT_NE(missing.error().find("param 'model': /nonexistent/hand.tflite: cannot open the file (fetch it: bash tools/fetch_models.sh)"),
            std::string::npos)
      << missing.error();
  NodeRunner bad("HandLandmarks", "{crop: wrist}");
  EXPECT_NE(bad.error().find("crop"), std::string::npos) << bad.error();
  EXPECT_NE(bad.error().find("palm, box, frame"), std::string::npos) << bad.error();
  if (!have_model()) return;
  NodeRunner palm("HandLandmarks", "{model: '" + kModels + "palm_detection_lite.tflite'}");
  EXPECT_NE(palm.error().find("param 'model': " + kModels + "palm_detection_lite.tflite: operator "), std::string::npos)
      << palm.error();
}

TEST(HandLandmarks, AnEmptySceneIsRejectedAsNoHand) {
  NEEDS_MODEL();
  test::load_plugins();
  NodeRunner r("HandLandmarks", "{model: '" + kLite + "', crop: frame}");
  ASSERT_TRUE(r.ok()) << r.error();
  Frame f;
  f.bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(140, 150, 160));
  r.push("FRAME", f);
  ASSERT_TRUE(r.run().is_ok());
  EXPECT_EQ(r.last<Features>("FEATURES").reject_reason, "no_hand");
  EXPECT_TRUE(r.last<Features>("FEATURES").values.empty());
}

TEST(HandLandmarks, TheModelThroughTheReaderFindsTheFingersOfRealHands) {
  // The sign-language digits 1-5 (real photos): the first 10 of each class, the whole frame as the crop. A layout
  // error anywhere in the reader (weights, padding, strides) gives landmarks that no rule can count.
  NEEDS_MODEL();
  if (gf::test::shared_data().empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): real photos are needed";
  test::load_plugins();
  NodeRunner r("HandLandmarks", "{model: '" + kLite + "', crop: frame}");
  ASSERT_TRUE(r.ok()) << r.error();
  int right = 0, total = 0;
  for (int label = 1; label <= 5; ++label) {
    std::vector<std::filesystem::path> files;
    for (auto& e : std::filesystem::directory_iterator(gf::test::shared_data() + "/sign-language-digits/Dataset/" + std::to_string(label)))
      files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (std::size_t i = 0; i < 10 && i < files.size(); ++i) {
      Frame f;
      f.bgr = cv::imread(files[i].string());
      ASSERT_FALSE(f.bgr.empty()) << files[i];
      r.push("FRAME", f);
      ASSERT_TRUE(r.run().is_ok());
      const Features& out = r.last<Features>("FEATURES");
      ASSERT_TRUE(out.reject_reason.empty()) << files[i] << ": " << out.reject_reason;
      ASSERT_EQ(out.points.size(), 21u);
      for (auto& p : out.points) {
        EXPECT_GT(p.x, -0.2 * f.bgr.cols);
        EXPECT_LT(p.x, 1.2 * f.bgr.cols);
      }
      right += raised(out.points) == label;
      ++total;
    }
  }
  std::cout << "fingers read off the landmarks: " << right << " of " << total << "\n";
  EXPECT_GE(right, 45) << "of " << total;
}
