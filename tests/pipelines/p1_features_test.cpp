// ContourHuFingertips: Hu moments against cv::HuMoments; fingertip counts on rendered hands (0-5 fingers, many
// rotations) against their labels.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <set>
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

// The fingertips' filled contour: for a traced contour FilledContour's row crossings, otherwise drawn from the
// contour's corners (contour_corners + cv::fillPoly). Both cover the same pixels as cv::drawContours(FILLED) of every
// point, on the traced contours of rendered hands and of speckle of every density, and (the fill) on polygons with
// long steps (kept as they are). The corners are a subset of the contour, in its order.
TEST(Fingertips, TheFilledContourFromItsCornersIsDrawContoursOfEveryPoint) {
  std::vector<std::vector<cv::Point>> contours;
  synth::Options o;
  o.difficulty = synth::Difficulty::Hard;
  synth::Renderer r(77);
  const synth::Person person = r.sample_person(o);
  for (int i = 0; i < 30; ++i) {
    cv::Mat mask = r.render(r.sample_scene(person, i % 6, o)).mask;
    std::vector<std::vector<cv::Point>> c;
    cv::findContours(mask, c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    for (auto& x : c) contours.push_back(std::move(x));
  }
  const std::size_t hands = contours.size();
  cv::RNG rng(9);
  for (int t = 0; t < 150; ++t) {
    cv::Mat noise(rng.uniform(12, 160), rng.uniform(12, 160), CV_8UC1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    std::vector<std::vector<cv::Point>> c;
    cv::findContours(noise > rng.uniform(20, 250), c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    for (auto& x : c) contours.push_back(std::move(x));
  }
  for (int t = 0; t < 100; ++t) {  // random polygons: long steps, crossings, repeated points
    std::vector<cv::Point> poly;
    for (int k = rng.uniform(3, 40); k > 0; --k) {
      poly.emplace_back(rng.uniform(0, 60), rng.uniform(0, 60));
      if (rng.uniform(0, 4) == 0) poly.push_back(poly.back() + cv::Point(rng.uniform(-1, 2), rng.uniform(-1, 2)));
    }
    contours.push_back(poly);
  }
  std::size_t points = 0, corners = 0, compared = 0, by_rows = 0;  // of the hands' contours
  HuTipParams tp;
  cv::Mat raster;
  for (std::size_t ci = 0; ci < contours.size(); ++ci) {
    const std::vector<cv::Point>& c = contours[ci];
    const std::vector<cv::Point> k = contour_corners(c);
    if (ci < hands) {
      points += c.size();
      corners += k.size();
    }
    for (std::size_t i = 0, j = 0; i < k.size(); ++i, ++j) {  // an ordered subset
      while (j < c.size() && c[j] != k[i]) ++j;
      ASSERT_LT(j, c.size());
    }
    const cv::Rect box = cv::boundingRect(c);
    cv::Mat want = cv::Mat::zeros(box.size(), CV_8UC1);
    cv::drawContours(want, std::vector<std::vector<cv::Point>>{c}, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8,
                     cv::noArray(), 0, -box.tl());
    // What fingertips() reads: for a traced contour (unit steps) the rows' crossings, every pixel of the box and of a
    // ring around it; for one with longer steps its raster, filled this way.
    FilledContour rows;
    if (rows.build(c, box)) {
      for (int y = box.y - 1; y <= box.br().y; ++y)
        for (int x = box.x - 1; x <= box.br().x; ++x) {
          const cv::Point q(x, y);
          const bool want_in = box.contains(q) && want.at<uchar>(q - box.tl()) != 0;
          ASSERT_EQ(rows.contains(q), want_in) << c.size() << " points, at " << q;
        }
      ++by_rows;
    } else if (c.size() >= 12) {
      fingertips(c, cv::Point2d(box.x + box.width / 2.0, box.y + box.height / 2.0), {640, 480}, tp, &raster);
      ASSERT_EQ(cv::countNonZero(raster(cv::Rect(0, 0, box.width, box.height)) != want), 0) << c.size() << " points";
      ++compared;
    }
    cv::Mat got = cv::Mat::zeros(box.size(), CV_8UC1);
    const cv::Point* p = k.data();
    const int n = static_cast<int>(k.size());
    cv::fillPoly(got, &p, &n, 1, cv::Scalar(255), cv::LINE_8, 0, -box.tl());
    ASSERT_EQ(cv::countNonZero(got != want), 0) << c.size() << " points";
  }
  std::printf("%zu contours (%zu by their rows' crossings, %zu through fingertips' raster); the hands' %zu: %zu points, "
              "%zu corners\n", contours.size(), by_rows, compared, hands, points, corners);
  EXPECT_GT(by_rows, 1000u);
  EXPECT_GT(compared, 50u);
  EXPECT_LT(corners, points * 3 / 4) << "a traced hand contour is mostly runs of equal steps";
}

// hull_vertices (the hull of each row's two end points) has the vertices of cv::convexHull of every point, on traced
// contours of rendered hands and speckle, on filled and hollow rectangles (long collinear edges) and on random point
// sets with repeats.
TEST(Fingertips, TheHullFromTheRowsEndsHasTheVerticesOfTheWholeContoursHull) {
  std::vector<std::vector<cv::Point>> sets;
  synth::Options o;
  synth::Renderer r(78);
  const synth::Person person = r.sample_person(o);
  for (int i = 0; i < 20; ++i) {
    std::vector<std::vector<cv::Point>> c;
    cv::findContours(r.render(r.sample_scene(person, i % 6, o)).mask, c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    for (auto& x : c) sets.push_back(std::move(x));
  }
  cv::RNG rng(12);
  for (int t = 0; t < 200; ++t) {
    cv::Mat m(rng.uniform(3, 120), rng.uniform(3, 120), CV_8UC1);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    m = m > rng.uniform(20, 250);
    if (t % 3 == 0) cv::rectangle(m, cv::Rect(1, 1, m.cols - 2, m.rows - 2), cv::Scalar(255), t % 2 ? 1 : cv::FILLED);
    std::vector<std::vector<cv::Point>> c;
    cv::findContours(m, c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    for (auto& x : c) sets.push_back(std::move(x));
    std::vector<cv::Point> pts;
    for (int k = rng.uniform(1, 60); k > 0; --k) pts.emplace_back(rng.uniform(0, 12), rng.uniform(0, 12));
    sets.push_back(pts);
  }
  for (const auto& c : sets) {
    std::vector<int> idx;
    cv::convexHull(c, idx, false, false);
    std::set<std::pair<int, int>> want, got;
    for (int i : idx) want.insert({c[static_cast<std::size_t>(i)].x, c[static_cast<std::size_t>(i)].y});
    for (const cv::Point& p : hull_vertices(c, cv::boundingRect(c))) got.insert({p.x, p.y});
    ASSERT_EQ(got, want) << c.size() << " points";
  }
  EXPECT_GT(sets.size(), 1000u);
}
