// ContourHuFingertips: Hu moments against cv::HuMoments; fingertip counts on rendered hands (0-5 fingers, many
// rotations) against their labels.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "contour_hu_fingertips_node.hpp"
#include "hand_renderer.hpp"
#include "region_gate_p1_node.hpp"

using namespace gf;

TEST(ContourHu, BoundaryMomentsAreCvHuMomentsOfTheContourPixelsRegionMomentsOfThePolygon) {
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::ellipse(m, {100, 90}, {50, 70}, 20, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::rectangle(m, cv::Rect(80, 140, 40, 50), cv::Scalar(255), cv::FILLED);
  std::vector<std::vector<cv::Point>> cs;
  cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(cs.size(), 1u);
  // Boundary: the contour's pixels as an image, through OpenCV.
  cv::Mat boundary = cv::Mat::zeros(m.size(), CV_8UC1);
  for (auto& p : cs[0]) boundary.at<uchar>(p) = 255;
  double want[7];
  // OpenCV's moments of that image, with the curve normalisation eta_pq = mu_pq / mu00^(p+q+1).
  cv::Moments bm = cv::moments(boundary, true);
  for (auto [nu, mu, e] : {std::tuple{&bm.nu20, bm.mu20, 3}, {&bm.nu11, bm.mu11, 3}, {&bm.nu02, bm.mu02, 3},
                           {&bm.nu30, bm.mu30, 4}, {&bm.nu21, bm.mu21, 4}, {&bm.nu12, bm.mu12, 4}, {&bm.nu03, bm.mu03, 4}})
    *nu = mu / std::pow(bm.m00, e);
  cv::HuMoments(bm, want);
  auto got = contour_hu(cs[0], true);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(got[i], want[i], 1e-9 * std::abs(want[i]) + 1e-15) << "hu" << i + 1;
  cv::HuMoments(cv::moments(cs[0]), want);
  got = contour_hu(cs[0], false);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(got[i], want[i], 1e-12 * std::abs(want[i]) + 1e-18) << "hu" << i + 1;
}

TEST(ContourHu, BoundaryMomentsDoNotChangeWithTheShapesSize) {
  // The same hand-like shape drawn at 1x and 3x: boundary Hu moments agree to discretisation (OpenCV's area
  // normalisation applied to the contour pixels would scale hu1 by about 3).
  std::array<double, 7> hu[2];
  for (int k = 0; k < 2; ++k) {
    const int s = k == 0 ? 1 : 3;
    cv::Mat m = cv::Mat::zeros(220 * s, 220 * s, CV_8UC1);
    cv::ellipse(m, cv::Point(100, 90) * s, cv::Size(50, 70) * s, 20, 0, 360, cv::Scalar(255), cv::FILLED);
    cv::rectangle(m, cv::Rect(80 * s, 140 * s, 40 * s, 50 * s), cv::Scalar(255), cv::FILLED);
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(m, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    hu[k] = contour_hu(cs[0], true);
  }
  EXPECT_NEAR(hu[1][0] / hu[0][0], 1.0, 0.03);
  EXPECT_NEAR(hu[1][1] / hu[0][1], 1.0, 0.06);
}

TEST(Fingertips, CountsOnRenderedHandsAtManyRotations) {
  HuTipParams tp;
  GateP1Params gp;
  gp.border = "keep";  // the forearm runs off the image
  gp.aspect_max = 100;       // rotated hands with their forearm are any shape
  gp.aspect_min = 0.01;
  std::map<int, std::pair<int, int>> per_count;  // count -> (exact, total)
  int exact = 0, total = 0;
  // Seeds that took no part in choosing k_ratio, angle_max and wrist_margin (those were swept on 101, 202, 303).
  for (std::uint64_t seed : {21u, 404u, 505u, 606u})
  for (auto d : {synth::Difficulty::Easy, synth::Difficulty::Medium, synth::Difficulty::Hard}) {
    synth::Options o;
    o.difficulty = d;
    synth::Renderer r(seed);
    std::vector<synth::Person> persons;
    for (int i = 0; i < 6; ++i) persons.push_back(r.sample_person(o));
    for (int i = 0; i < 120; ++i) {
      const int k = i % 6;
      synth::Scene s = r.sample_scene(persons[static_cast<std::size_t>(i) % persons.size()], k, o);
      synth::Rendered img = r.render(s);
      cv::Mat hand;
      HandRegions regions;
      region_gate_p1(img.mask, gp, hand, regions);
      ASSERT_TRUE(regions.reject_reason.empty()) << regions.reject_reason;
      const int got = static_cast<int>(contour_hu_fingertips(regions, tp).values[7]);
      per_count[k].second++;
      total++;
      if (got == k) {
        per_count[k].first++;
        exact++;
      }
    }
  }
  for (auto& [k, v] : per_count)
    std::printf("fingertips %d: %d/%d exact (%.1f%%)\n", k, v.first, v.second, 100.0 * v.first / v.second);
  const double rate = 100.0 * exact / total;
  std::printf("fingertips overall: %.1f%% exact of %d rendered hands (rotations up to +-40 degrees)\n", rate, total);
  EXPECT_GE(rate, 98.0) << "the issue's target: >= 98% exact on synth";
}
