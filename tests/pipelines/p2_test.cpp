// Pipeline P2's nodes against plain OpenCV and per-pixel references, on drawn shapes with known answers, and the
// P2 figure on the real digits (skipping visibly without ../shared).
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"
#include "digits_eval.hpp"
#include "io_env.hpp"
#include "node_runner.hpp"
#include "pixel_transition_count_node.hpp"
#include "region_gate_p2_node.hpp"
#include "skin_rgb_hsv_node.hpp"

using namespace gf;
using gf::testing::NodeRunner;

namespace {

cv::Mat random_bgr(int seed, int w = 320, int h = 240) {
  cv::Mat m(h, w, CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  // Plus a band of skin-like colours so both outcomes are well covered.
  for (int y = 0; y < h / 3; ++y)
    for (int x = 0; x < w; ++x) {
      const int r = rng.uniform(90, 256), g = rng.uniform(40, r), b = rng.uniform(0, g);
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(b), static_cast<uchar>(g), static_cast<uchar>(r));
    }
  return m;
}

cv::Mat random_mask(int seed, int w = 200, int h = 150, double p = 0.5) {
  cv::Mat m(h, w, CV_8UC1);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<uchar>(y, x) = rng.uniform(0.0, 1.0) < p ? 255 : 0;
  return m;
}

// A hand drawn upright then rotated about the palm centre: a palm, a forearm to the bottom edge, and `k` fingers
// as bars fanning up from the palm's top.
cv::Mat drawn_hand(int k, double angle_deg, cv::Size size = {640, 480}) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  const cv::Point2f c(320, 300);
  std::vector<std::vector<cv::Point2f>> polys;
  polys.push_back({{250, 230}, {390, 230}, {390, 370}, {250, 370}});   // palm
  polys.push_back({{275, 370}, {365, 370}, {370, 480}, {270, 480}});   // forearm
  const float xs[5] = {255, 283, 311, 339, 367};
  for (int i = 0; i < k; ++i) polys.push_back({{xs[i], 232}, {xs[i] + 18, 232}, {xs[i] + 18, 120}, {xs[i], 120}});
  const cv::Mat R = cv::getRotationMatrix2D(c, angle_deg, 1.0);
  for (auto& poly : polys) {
    std::vector<cv::Point2f> out;
    cv::transform(poly, out, R);
    std::vector<cv::Point> pts(out.begin(), out.end());
    cv::fillConvexPoly(m, pts, cv::Scalar(255));
  }
  return m;
}

}  // namespace

TEST(SkinRgbHsv, MatchesAPerPixelReferenceFromOpenCvsFloatHsv) {
  test::load_plugins();
  for (auto [hmin, hmax, smin, smax] : {std::array<double, 4>{2, 28, 50, 200}, {5, 40, 25, 230}}) {
    cv::Mat img = random_bgr(static_cast<int>(hmax));
    cv::Mat got;
    skin_rgb_hsv(img, got, hmin, hmax, smin, smax);
    // Reference: OpenCV's float HSV (H in degrees, S in 0..1), the rule written out per pixel.
    cv::Mat f, hsv;
    img.convertTo(f, CV_32FC3, 1.0 / 255);
    cv::cvtColor(f, hsv, cv::COLOR_BGR2HSV);
    int compared = 0, on = 0, mismatches = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        const cv::Vec3f q = hsv.at<cv::Vec3f>(y, x);
        const double H = q[0], S = q[1] * 255.0;
        // Skip pixels that sit on a bound to within float rounding: either answer is right there.
        if (std::abs(H - hmin) < 1e-3 || std::abs(H - hmax) < 1e-3 || std::abs(S - smin) < 1e-3 || std::abs(S - smax) < 1e-3)
          continue;
        const bool want = p[2] > p[1] && p[1] > p[0] && H > hmin && H < hmax && S > smin && S < smax;
        ++compared;
        on += want;
        mismatches += want != (got.at<uchar>(y, x) == 255);
      }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(on, 1000);
    EXPECT_GT(compared - on, 1000);
  }
  NodeRunner r("SkinRgbHsv", "{h_min: 30, h_max: 20}");
  EXPECT_EQ(r.error(), "open failed: h_min must be below h_max");
}

TEST(BinaryOps, MedianIsCvMedianBlurOnMasks) {
  for (int k : {3, 5, 7, 9}) {
    cv::Mat m = random_mask(k), want, got;
    cv::medianBlur(m, want, k);
    binary_median(m, got, k);
    EXPECT_EQ(cv::countNonZero(want != got), 0) << "k=" << k;
  }
}

TEST(BinaryOps, LargestComponentAndScanBoundsMatchOpenCv) {
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::circle(m, {80, 80}, 40, cv::Scalar(255), cv::FILLED);
  cv::rectangle(m, cv::Rect(150, 100, 120, 90), cv::Scalar(255), cv::FILLED);
  cv::line(m, {10, 230}, {300, 200}, cv::Scalar(255), 1);  // a thin 8-connected line
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8);
  int best = 1;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  cv::Mat got;
  int total = 0, kept = 0;
  const int area = largest_component(m, 400, got, total, kept);
  EXPECT_EQ(area, stats.at<int>(best, cv::CC_STAT_AREA));
  EXPECT_EQ(cv::countNonZero((labels == best) != got), 0);
  EXPECT_EQ(total, cv::countNonZero(m));
  EXPECT_EQ(kept, 2) << "the line (about 290 px) is under 400 px";
  std::vector<cv::Point> nz;
  cv::findNonZero(m, nz);
  EXPECT_EQ(scan_bounds(m), cv::boundingRect(nz));
  EXPECT_EQ(scan_bounds(cv::Mat::zeros(5, 5, CV_8UC1)), cv::Rect());
}

// On random masks of every density, with and without ties between the largest regions: the largest region, its
// mask, the total and the count of large ones are the labelling's (its lowest label wins a tie).
TEST(BinaryOps, LargestComponentIsTheLabellingsOnRandomMasksAndTies) {
  cv::RNG rng(31);
  GateScratch scratch;
  for (int t = 0; t < 120; ++t) {
    SCOPED_TRACE("mask " + std::to_string(t));
    const cv::Size size(rng.uniform(8, 330), rng.uniform(8, 250));
    cv::Mat noise(size, CV_8UC1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::Mat m = noise > rng.uniform(100, 256);
    if (t % 3 == 0) {  // two equal rectangles, one a row lower and further left, in the same row of 2 x 2 blocks:
      m.setTo(0);      // raster order and cv::connectedComponents' label order disagree
      const int w = size.width / 4, h = size.height / 3;
      cv::rectangle(m, cv::Rect(size.width / 2 + 1, 2, w, h), cv::Scalar(255), cv::FILLED);
      cv::rectangle(m, cv::Rect(1, 3, w, h), cv::Scalar(255), cv::FILLED);
    } else {
      cv::ellipse(m, {rng.uniform(0, size.width), rng.uniform(0, size.height)}, {size.width / 5, size.height / 4},
                  rng.uniform(0, 180), 0, 360, cv::Scalar(255), cv::FILLED);
    }
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
    const int min_area = rng.uniform(1, 300);
    int best = 0, want_kept = 0;
    for (int i = 1; i < n; ++i) {
      const int a = stats.at<int>(i, cv::CC_STAT_AREA);
      if (a < min_area) continue;
      ++want_kept;
      if (!best || a > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
    }
    cv::Mat got;
    int total = 0, kept = 0;
    const int area = largest_component(m, min_area, got, total, kept, t % 2 ? &scratch : nullptr);
    EXPECT_EQ(total, cv::countNonZero(m));
    EXPECT_EQ(kept, want_kept);
    if (!best) {
      EXPECT_EQ(area, 0);
      EXPECT_EQ(cv::countNonZero(got), 0);
      continue;
    }
    EXPECT_EQ(area, stats.at<int>(best, cv::CC_STAT_AREA));
    EXPECT_EQ(cv::countNonZero((labels == best) != got), 0);
  }
}

TEST(RegionGateP2, GatesByAreaAndWidensTheRectangle) {
  GateP2Params p;
  cv::Mat hand;
  HandRegions r;
  cv::Mat m = cv::Mat::zeros(480, 640, CV_8UC1);
  region_gate_p2(m, p, hand, r);
  EXPECT_EQ(r.reject_reason, "no_skin");
  cv::rectangle(m, cv::Rect(100, 100, 100, 150), cv::Scalar(255), cv::FILLED);  // 4.9% of the image
  region_gate_p2(m, p, hand, r);
  EXPECT_EQ(r.reject_reason, "too_small");
  cv::rectangle(m, cv::Rect(300, 150, 200, 200), cv::Scalar(255), cv::FILLED);  // 13%: the hand
  region_gate_p2(m, p, hand, r);
  ASSERT_TRUE(r.reject_reason.empty());
  ASSERT_EQ(r.regions.size(), 1u);
  EXPECT_EQ(r.regions[0].box, cv::Rect(295, 145, 210, 210)) << "5 px each side";
  EXPECT_NEAR(r.regions[0].centroid.x, 399.5, 0.01);
  EXPECT_NEAR(r.regions[0].centroid.y, 249.5, 0.01);
  // Only the chosen region; the closing with a discrete 5x5 ellipse trims 3 px off each corner.
  EXPECT_EQ(cv::countNonZero(hand), 200 * 200 - 4 * 3);
  // The rectangle is clipped to the image.
  m.setTo(0);
  cv::rectangle(m, cv::Rect(0, 0, 300, 200), cv::Scalar(255), cv::FILLED);
  region_gate_p2(m, p, hand, r);
  EXPECT_EQ(r.regions[0].box, cv::Rect(0, 0, 305, 205));
}

// Within +-5 degrees (a lone index finger miscounts from 6). Beyond that the palm's upper corner rises into the top 7/24 band (the rectangle runs down
// the forearm to the image edge, so the band is tall) and counts as a finger: the published method's limit.
TEST(PixelTransitionCount, CountsDrawnFingersAtSeveralRotations) {
  GateP2Params gp;
  TransitionParams tp;
  for (int k = 1; k <= 5; ++k)
    for (double a : {-5.0, -2.5, 0.0, 2.5, 5.0}) {
      cv::Mat hand;
      HandRegions r;
      region_gate_p2(drawn_hand(k, a), gp, hand, r);
      ASSERT_TRUE(r.reject_reason.empty());
      Features f = pixel_transition_count(hand, r, tp);
      EXPECT_EQ(f.values[0], k) << k << " fingers at " << a << " degrees";
      EXPECT_EQ(f.values[1], 2 * k);
      EXPECT_EQ(static_cast<int>(f.points.size()), k);
      if (k == 5) {
        EXPECT_TRUE(f.reject_reason.empty()) << "an upright five is centred";
      }
    }
}

TEST(PixelTransitionCount, FiveOffCentreIsRejectedAndTheThresholdCanScale) {
  GateP2Params gp;
  cv::Mat m = drawn_hand(5, 0);
  cv::rectangle(m, cv::Rect(390, 240, 120, 120), cv::Scalar(255), cv::FILLED);  // a bulge: the centroid moves
  cv::Mat hand;
  HandRegions r;
  region_gate_p2(m, gp, hand, r);
  TransitionParams tp;
  Features f = pixel_transition_count(hand, r, tp);
  EXPECT_EQ(f.values[0], 5);
  EXPECT_GE(f.values[2], 16);
  EXPECT_EQ(f.reject_reason, "five_off_centre");
  tp.scale_distance = true;
  tp.five_distance_ratio = 0.2;  // 0.2 x the rectangle's ~370 px height
  EXPECT_TRUE(pixel_transition_count(hand, r, tp).reject_reason.empty());
  HandRegions rejected;
  rejected.reject_reason = "too_small";
  EXPECT_EQ(pixel_transition_count(hand, rejected, tp).reject_reason, "too_small");
}

TEST(FingerCountRule, MapsCountsAndPassesRejectionsOn) {
  test::load_plugins();
  auto run = [](const std::string& params, Features f) {
    NodeRunner r("FingerCountRule", params);
    EXPECT_TRUE(r.ok()) << r.error();
    r.push("FEATURES", std::move(f));
    EXPECT_TRUE(r.run().is_ok());
    return r.last<Gesture>("GESTURE");
  };
  Features three{{"fingers"}, {3}, {}, ""};
  Gesture g = run("{}", three);
  EXPECT_EQ(g.label, "3");
  EXPECT_FALSE(g.rejected);
  EXPECT_DOUBLE_EQ(g.score, 1.0);
  EXPECT_EQ(run("{labels: {3: turn_left}}", three).label, "turn_left");
  EXPECT_EQ(run("{labels: {2: x}}", three).reason, "no_label");
  EXPECT_EQ(run("{}", Features{{"fingers"}, {0}, {}, ""}).reason, "count_out_of_range");
  EXPECT_EQ(run("{min_count: 0}", Features{{"fingers"}, {0}, {}, ""}).label, "0");
  Gesture r = run("{}", Features{{"fingers"}, {5}, {}, "five_off_centre"});
  EXPECT_TRUE(r.rejected);
  EXPECT_EQ(r.reason, "five_off_centre");
  NodeRunner bad("FingerCountRule", "{labels: {one: x}}");
  EXPECT_EQ(bad.error(), "open failed: labels: key 'one' is not a finger count");
}

TEST(P2Pipeline, RunsOnSyntheticScenesWithAGesturePerFrame) {
  std::vector<Gesture> out;
  RunResult r = test::run_yaml("include: [" + std::string(GF_SOURCE_DIR) + "/pipelines/include/p2_core.yaml]\n"
                               "threads: 2\nnodes:\n"
                               "  - {id: cam, type: SynthSource, params: {count: 25, width: 320, height: 240, classes: ['1','2','3','4','5']}, outputs: {FRAME: frames}}\n",
                               nullptr, {{"p2.gesture", [&](const Packet& p) { out.push_back(p.get<Gesture>()); }}});
  ASSERT_TRUE(r.ok) << r.stop_reason;
  EXPECT_EQ(out.size(), 25u) << "rejections are gestures too";
}

TEST(RealData, P2OnSignLanguageDigits) {
  if (gf::test::shared_data().empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): real-data test skipped";
  // Measured 2026-12-14 (floors = measured - 3 points): the paper's thresholds 3.3% with 89.1% rejected as
  // too_small; hue up to 40 degrees and saturation from 25: 39.5%, nothing rejected.
  auto faithful = gf::test::figures_on_digits("p2_rules_digits.yaml", "p2.gesture");
  EXPECT_EQ(faithful.n, 1032u);
  EXPECT_GE(faithful.accuracy, 3.3 - 3.0);
  auto wide = gf::test::figures_on_digits("p2_rules_digits.yaml", "p2.gesture", {"p2_skin.h_max=40", "p2_skin.s_min=25"});
  EXPECT_GE(wide.accuracy, 39.5 - 3.0);
  // P1's skin step in front of P2's gating and count: 39.3%, nothing rejected.
  auto mix = gf::test::figures_on_digits("mix_ycbcr_transitions.yaml", "p2.gesture");
  EXPECT_EQ(mix.n, 1032u);
  EXPECT_GE(mix.accuracy, 39.3 - 3.0);
  std::printf("P2 on the digits 1-5: paper thresholds %.1f%% (%.1f%% rejected); h_max 40, s_min 25: %.1f%% (%.1f%% "
              "rejected); mix_ycbcr_transitions %.1f%% (%.1f%% rejected)\n",
              faithful.accuracy, faithful.rejected, wide.accuracy, wide.rejected, mix.accuracy, mix.rejected);
}

TEST(RealData, P1TipsRuleOnSignLanguageDigits) {
  if (gf::test::shared_data().empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): real-data test skipped";
  // Measured 2026-12-14: 89.9% on classes 0-5 (1237 images), 0.5% rejected (aspect).
  auto f = gf::test::figures_on_digits("p1_tips_rule_digits.yaml", "p1t.gesture");
  EXPECT_EQ(f.n, 1237u);
  EXPECT_GE(f.accuracy, 89.9 - 3.0);
  std::printf("p1_tips_rule on the digits 0-5: %.1f%% (%.1f%% rejected)\n", f.accuracy, f.rejected);
}
