// ConvexityFingerCount on drawn hands: a palm with n fanned fingers has n - 1 gaps between them.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "convexity_count.hpp"
#include "image_counter.hpp"
#include "node_runner.hpp"

namespace {

// A palm (a disc) with `n` round-tipped fingers fanned out above it, as one contour.
gf::HandRegions hand(int n) {
  cv::Mat m = cv::Mat::zeros(320, 320, CV_8UC1);
  const cv::Point centre(160, 220);
  cv::circle(m, centre, 60, cv::Scalar(255), cv::FILLED);
  for (int i = 0; i < n; ++i) {
    const double a = (-12.0 * (n - 1) + 24.0 * i) * CV_PI / 180.0;  // 24 degrees apart
    const cv::Point tip(centre.x + static_cast<int>(150 * std::sin(a)), centre.y - static_cast<int>(150 * std::cos(a)));
    cv::line(m, centre, tip, cv::Scalar(255), 18);
    cv::circle(m, tip, 9, cv::Scalar(255), cv::FILLED);
  }
  std::vector<std::vector<cv::Point>> c;
  cv::findContours(m, c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  gf::HandRegions r;
  r.image_size = m.size();
  gf::HandRegion h;
  h.contour = c.front();
  h.box = cv::boundingRect(h.contour);
  r.regions.push_back(h);
  return r;
}

double fingers_of(const gf::HandRegions& r, const std::string& params = "{}") {
  gf::testing::NodeRunner run(my_plugin::ConvexityFingerCount::spec(), [] { return std::make_unique<my_plugin::ConvexityFingerCount>(); },
                              params);
  EXPECT_TRUE(run.ok()) << run.error();
  run.push("REGIONS", r);
  EXPECT_TRUE(run.run().is_ok());
  return run.last<gf::Features>("FEATURES").values.at(0);
}

}  // namespace

TEST(ConvexityFingerCount, CountsTheGapsBetweenFingers) {
  for (int n = 2; n <= 5; ++n) EXPECT_EQ(fingers_of(hand(n)), n) << n << " fingers";
  EXPECT_EQ(fingers_of(hand(1)), 1);   // no gap, tall box
  EXPECT_EQ(fingers_of(hand(0)), 0);   // a fist: no gap, squat box
}

TEST(ConvexityFingerCount, RejectedRegionsStayRejectedAndBadParamsAreRefused) {
  gf::HandRegions none;
  none.reject_reason = "too_small";
  gf::testing::NodeRunner run(my_plugin::ConvexityFingerCount::spec(), [] { return std::make_unique<my_plugin::ConvexityFingerCount>(); });
  run.push("REGIONS", none);
  ASSERT_TRUE(run.run().is_ok());
  EXPECT_EQ(run.last<gf::Features>("FEATURES").reject_reason, "too_small");
  gf::testing::NodeRunner bad(my_plugin::ConvexityFingerCount::spec(), [] { return std::make_unique<my_plugin::ConvexityFingerCount>(); },
                              "{min_depth: 2}");
  EXPECT_FALSE(bad.ok());
}

// Once warm, a frame allocates no image in the node (what the shipped nodes' SteadyState tests check).
TEST(ConvexityFingerCount, AllocatesNoImageOnceWarm) {
  const gf::HandRegions r = hand(4);
  gf::testing::ImageCounter images(320 * 320 / 4);  // a quarter of the frame's pixels in bytes
  gf::testing::NodeRunner run(my_plugin::ConvexityFingerCount::spec(), [] { return std::make_unique<my_plugin::ConvexityFingerCount>(); });
  ASSERT_TRUE(run.ok()) << run.error();
  int warm_allocations = 0;
  for (int i = 0; i < 10; ++i) {
    run.push("REGIONS", r);
    const int before = images.count.load();
    {
      gf::testing::InstalledAllocator hook(&images);
      ASSERT_TRUE(run.run().is_ok());
    }
    if (i >= 2) warm_allocations += images.count.load() - before;
    EXPECT_EQ(run.last<gf::Features>("FEATURES").values.at(0), 4);
    run.clear_outputs();
  }
  EXPECT_EQ(warm_allocations, 0);
}
