// RegionGateP1 on drawn regions with known answers, against cv::connectedComponentsWithStats and findContours.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"
#include "region_gate_p1_node.hpp"

using namespace gf;

namespace {
HandRegions gate(const cv::Mat& m, GateP1Params p = {}) {
  cv::Mat hand;
  HandRegions r;
  region_gate_p1(m, p, hand, r);
  if (r.reject_reason.empty()) {
    EXPECT_EQ(cv::countNonZero(hand), r.regions[0].area);
  }
  return r;
}
}  // namespace

TEST(RegionGateP1, EachGateAndItsReason) {
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);  // 76800 px: 2% = 1536
  EXPECT_EQ(gate(m).reject_reason, "no_skin");
  cv::rectangle(m, cv::Rect(10, 10, 30, 40), cv::Scalar(255), cv::FILLED);  // 1200 px
  EXPECT_EQ(gate(m).reject_reason, "too_small");
  cv::rectangle(m, cv::Rect(100, 100, 120, 40), cv::Scalar(255), cv::FILLED);  // K = 0.33
  EXPECT_EQ(gate(m).reject_reason, "aspect");
  cv::rectangle(m, cv::Rect(250, 120, 50, 120), cv::Scalar(255), cv::FILLED);  // K = 2.4, touches the bottom
  EXPECT_EQ(gate(m).reject_reason, "touches_border");
  GateP1Params keep;
  keep.border = "keep";
  HandRegions r = gate(m, keep);
  ASSERT_TRUE(r.reject_reason.empty());
  EXPECT_EQ(r.regions[0].box, cv::Rect(250, 120, 50, 120));
  // An inner region that passes every gate wins over the border one under `ignore`.
  cv::rectangle(m, cv::Rect(60, 150, 40, 60), cv::Scalar(255), cv::FILLED);  // 2400 px, K = 1.5
  r = gate(m);
  ASSERT_TRUE(r.reject_reason.empty());
  EXPECT_EQ(r.regions[0].box, cv::Rect(60, 150, 40, 60));
  EXPECT_NEAR(r.regions[0].centroid.x, 79.5, 1e-9);
  EXPECT_NEAR(r.regions[0].centroid.y, 179.5, 1e-9);
  // The contour is the region's outer boundary, in image coordinates.
  EXPECT_EQ(cv::boundingRect(r.regions[0].contour), cv::Rect(60, 150, 40, 60));
  EXPECT_EQ(r.regions[0].contour.size(), 2u * (39 + 59));
}

TEST(RegionGateP1, LargestOfSeveralAndAspectBounds) {
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::ellipse(m, {80, 120}, {30, 50}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::ellipse(m, {220, 120}, {35, 60}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  HandRegions r = gate(m);
  ASSERT_TRUE(r.reject_reason.empty());
  EXPECT_NEAR(r.regions[0].centroid.x, 220, 0.5);
  GateP1Params narrow;
  narrow.aspect_min = 1.8;  // both ellipses are about 1.7 tall
  EXPECT_EQ(gate(m, narrow).reject_reason, "aspect");
}

TEST(BinaryOps, ComponentsWithStatsAreOpenCvsOnNoisyMasks) {
  cv::RNG rng(5);
  for (int t = 0; t < 4; ++t) {
    cv::Mat noise(240, 320, CV_8UC1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::Mat m = noise > 200 - 40 * t;  // speckle of every density, blobs merging as it grows
    cv::circle(m, {80 + 30 * t, 80}, 40, cv::Scalar(255), cv::FILLED);
    cv::Mat l1, s1, c1, l2, s2, c2;
    const int n1 = cv::connectedComponentsWithStats(m, l1, s1, c1, 8, CV_32S);
    const int n2 = components_with_stats(m, l2, s2, c2);
    ASSERT_EQ(n1, n2);
    EXPECT_EQ(cv::countNonZero(l1 != l2), 0);
    EXPECT_EQ(cv::countNonZero(s1 != s2), 0);
    EXPECT_LE(cv::norm(c1, c2, cv::NORM_INF), 1e-9);
  }
}
