// One-node tests (core/testing harness) of the basic plugin, each against the plain OpenCV call.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "node_runner.hpp"
#include "test_env.hpp"

using namespace gf;
using gf::testing::NodeRunner;

namespace {
cv::Mat random_image(int seed, int w = 97, int h = 61) {
  cv::Mat m(h, w, CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}
}  // namespace

TEST(ThresholdNode, MatchesCvThreshold) {
  test::load_plugins();
  for (bool invert : {false, true}) {
    NodeRunner r("Threshold", std::string("{threshold: 77, invert: ") + (invert ? "true" : "false") + "}");
    ASSERT_TRUE(r.ok()) << r.error();
    cv::Mat img = random_image(3);
    r.push("FRAME", Frame{img, "t", std::nullopt, {}});
    ASSERT_TRUE(r.run().is_ok());
    cv::Mat grey, want;
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    cv::threshold(grey, want, 77, 255, invert ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
    const Mask& got = r.last<Mask>("MASK");
    ASSERT_EQ(got.mask.size(), want.size());
    EXPECT_EQ(cv::norm(got.mask, want, cv::NORM_INF), 0);
  }
}

TEST(BlendNode, MatchesAddWeightedAndChecksAlignment) {
  test::load_plugins();
  NodeRunner r("Blend", "{alpha: 0.25}");
  ASSERT_TRUE(r.ok()) << r.error();
  cv::Mat a = random_image(1), b = random_image(2);
  r.push_packet("A", Packet::make(Frame{a, "a", std::nullopt, {}}, 5, 0));
  r.push_packet("B", Packet::make(Frame{b, "b", std::nullopt, {}}, 5, 0));
  ASSERT_TRUE(r.run().is_ok());
  cv::Mat want;
  cv::addWeighted(a, 0.25, b, 0.75, 0, want);
  EXPECT_EQ(cv::norm(r.last<Frame>("OUT").bgr, want, cv::NORM_INF), 0);
  EXPECT_EQ(r.outputs("OUT").back().seq(), 5u);

  r.push_packet("A", Packet::make(Frame{a, "a", std::nullopt, {}}, 6, 0));
  r.push_packet("B", Packet::make(Frame{b, "b", std::nullopt, {}}, 7, 0));
  Status st = r.run();
  EXPECT_TRUE(st.is_error());
  EXPECT_EQ(st.message(), "inputs from different frames: A is frame 6, B is frame 7");
}

TEST(IdentityNode, PassesTheSamePixelsAndFailsOnRequest) {
  test::load_plugins();
  NodeRunner r("Identity", "{fail_every: 2, fail_offset: 1, drop_every: 3, drop_offset: 0}");
  ASSERT_TRUE(r.ok()) << r.error();
  cv::Mat img = random_image(4);
  std::vector<std::string> results;
  for (int i = 0; i < 6; ++i) {
    r.push("IN", Frame{img, "t", std::nullopt, {}});
    Status st = r.run();
    results.push_back(st.is_error() ? "E" : (r.outputs("OUT").size() > 0 && r.outputs("OUT").back().seq() ==
                                                      static_cast<std::uint64_t>(i)
                                                  ? "P"
                                                  : "D"));
  }
  EXPECT_EQ(results, (std::vector<std::string>{"D", "E", "P", "E", "P", "E"}));
  EXPECT_EQ(r.last<Frame>("OUT").bgr.data, img.data) << "no pixel copy";
}

TEST(SyntheticSourceNode, EmitsCountFramesWithClock) {
  test::load_plugins();
  NodeRunner r("SyntheticSource", "{count: 3, width: 40, height: 30, fps: 10}");
  ASSERT_TRUE(r.ok()) << r.error();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(r.run().is_ok());
  EXPECT_TRUE(r.run().is_end_of_stream());
  const auto& out = r.outputs("FRAME");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[2].seq(), 2u);
  EXPECT_DOUBLE_EQ(out[2].timestamp(), 0.2);
  EXPECT_EQ(out[2].get<Frame>().bgr.size(), cv::Size(40, 30));
  EXPECT_NE(cv::norm(out[0].get<Frame>().bgr, out[1].get<Frame>().bgr, cv::NORM_L1), 0) << "the disc moves";
}

TEST(NodeRunner, RejectsBadParamsLikeTheValidator) {
  test::load_plugins();
  NodeRunner r("Threshold", "{threshold: 300}");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "<params>:1:1: node 'under_test' (Threshold): param 'threshold': 300 is outside [0, 255]\n");
}
