// RegionGateP1 on drawn regions with known answers, against cv::connectedComponentsWithStats and findContours.
#include <algorithm>
#include <cstring>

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

namespace {
// `n` masks of random sizes under `max`: speckle of a random density with up to three ellipses drawn on or cut out,
// reaching past every border; with `outline_every` > 0, every that-many-th mask's ellipses are one-pixel outlines.
std::vector<cv::Mat> speckle_masks(cv::RNG& rng, int n, cv::Size max, int outline_every) {
  std::vector<cv::Mat> masks;
  for (int t = 0; t < n; ++t) {
    const cv::Size size(rng.uniform(1, max.width), rng.uniform(1, max.height));
    cv::Mat noise(size, CV_8UC1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::Mat m = noise > rng.uniform(0, 256);
    const int thickness = outline_every > 0 && t % outline_every == 0 ? 1 : cv::FILLED;
    for (int b = rng.uniform(0, 4); b > 0; --b)
      cv::ellipse(m, {rng.uniform(-5, size.width + 5), rng.uniform(-5, size.height + 5)},
                  {rng.uniform(1, size.width + 2), rng.uniform(1, size.height + 2)}, rng.uniform(0, 180), 0, 360,
                  cv::Scalar(rng.uniform(0, 2) * 255), thickness);
    masks.push_back(m);
  }
  return masks;
}
}  // namespace

// The runs' components are the labelling's: each component's first run names a label, and the component's area, box,
// exact coordinate sums and painted mask are that label's; every label is some component's. Speckle of every
// density, blobs reaching every border, a mask of one row and of one column, an all-on mask, widths that are and are
// not multiples of the scan's 64-pixel words.
TEST(BinaryOps, RunComponentsAreTheLabellingsComponents) {
  cv::RNG rng(23);
  std::vector<cv::Mat> masks = speckle_masks(rng, 40, {203, 150}, 0);
  masks.push_back(cv::Mat(1, 77, CV_8UC1, cv::Scalar(9)));   // one row, on pixels that are not 255
  masks.push_back(cv::Mat(65, 1, CV_8UC1, cv::Scalar(255)));  // one column
  masks.push_back(cv::Mat::zeros(33, 17, CV_8UC1));
  // Rows of whole 64-pixel words (the scan packs them into bits): runs that end at the row's end, cross a word's edge,
  // or fill every word.
  masks.push_back(cv::Mat(5, 128, CV_8UC1, cv::Scalar(255)));
  for (const int w : {64, 192, 200}) {
    cv::Mat noise(37, w, CV_8UC1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::Mat m = noise > 90;
    m.col(w - 1).setTo(255);
    m.colRange(60, std::min(70, w)).setTo(255);
    masks.push_back(m);
  }
  RunComponents rc;  // one object for every mask: what a call leaves behind must not leak into the next
  for (std::size_t t = 0; t < masks.size(); ++t) {
    SCOPED_TRACE("mask " + std::to_string(t));
    const cv::Mat& m = masks[t];
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
    rc.build(m);
    ASSERT_EQ(static_cast<int>(rc.comps.size()), n - 1);
    std::vector<int> seen(static_cast<std::size_t>(n), 0);
    std::vector<int> first_run(rc.comps.size(), -1);
    for (std::size_t i = 0; i < rc.runs.size(); ++i) {
      const auto c = static_cast<std::size_t>(rc.runs[i].comp);
      if (first_run[c] < 0) first_run[c] = static_cast<int>(i);
    }
    for (std::size_t c = 0; c < rc.comps.size(); ++c) {
      const RunComponents::Run& r = rc.runs[static_cast<std::size_t>(first_run[c])];
      const int label = labels.at<int>(r.y, r.x0);
      ASSERT_GT(label, 0);
      ++seen[static_cast<std::size_t>(label)];
      const RunComponents::Component& k = rc.comps[c];
      EXPECT_EQ(k.area, stats.at<int>(label, cv::CC_STAT_AREA));
      EXPECT_EQ(k.box(), cv::Rect(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                                  stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT)));
      EXPECT_NEAR(static_cast<double>(k.sum_x) / k.area, centroids.at<double>(label, 0), 1e-9);
      EXPECT_NEAR(static_cast<double>(k.sum_y) / k.area, centroids.at<double>(label, 1), 1e-9);
      cv::Mat painted;
      rc.paint(static_cast<int>(c), painted, m.size());
      EXPECT_EQ(cv::countNonZero(painted != (labels == label)), 0);
      // Inside a box (its own, or one that cuts it or misses it): the same pixels, in the box's coordinates.
      for (const cv::Rect roi : {k.box(), cv::Rect(k.x0 + k.box().width / 2, k.y0 + 1, k.box().width, 3) & cv::Rect({0, 0}, m.size()),
                                 cv::Rect(0, 0, 1, 1)}) {
        if (roi.empty()) continue;
        cv::Mat part;
        rc.paint(static_cast<int>(c), part, roi);
        ASSERT_EQ(part.size(), roi.size());
        EXPECT_EQ(cv::countNonZero(part != (labels(roi) == label)), 0) << roi;
      }
    }
    for (int l = 1; l < n; ++l) EXPECT_EQ(seen[static_cast<std::size_t>(l)], 1) << "label " << l;
  }
}

TEST(BinaryOps, FirstBlocksAscendingAreTheLabellingsLabelOrder) {
  // HandSelect takes its candidates in cv::connectedComponents' label order from the runs: over random masks of
  // every density and blob size (thin diagonal chains, single pixels, components sharing row pairs), sorting the
  // components by first_blocks gives the labelling's order, and their areas and boxes are its stats.
  cv::RNG rng(2);
  RunComponents rc;
  std::vector<std::uint64_t> key;
  std::size_t comps = 0;
  for (int k = 0; k < 400; ++k) {
    const cv::Size sz(1 + rng.uniform(0, 160), 1 + rng.uniform(0, 120));
    cv::Mat noise(sz, CV_32F);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 1);
    if (k % 3) cv::GaussianBlur(noise, noise, {0, 0}, 0.5 + k % 5);
    double lo, hi;
    cv::minMaxLoc(noise, &lo, &hi);
    const cv::Mat m = noise > lo + (hi - lo) * (0.3 + 0.4 * (k % 7) / 6.0);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
    rc.build(m);
    ASSERT_EQ(static_cast<int>(rc.comps.size()), n - 1) << k;
    rc.first_blocks(key);
    std::vector<int> order(rc.comps.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)]; });
    for (int l = 1; l < n; ++l) {
      const RunComponents::Component& c = rc.comps[static_cast<std::size_t>(order[static_cast<std::size_t>(l - 1)])];
      ASSERT_EQ(c.area, stats.at<int>(l, cv::CC_STAT_AREA)) << "mask " << k << " label " << l;
      ASSERT_EQ(c.box(), cv::Rect(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                                  stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT)))
          << "mask " << k << " label " << l;
      // and the label's pixels are the component's first pixel's
      ASSERT_EQ(labels.at<int>(c.y0, c.first_x), l) << "mask " << k;
    }
    comps += rc.comps.size();
  }
  EXPECT_GT(comps, 10000u);
}

TEST(BinaryOps, AScratchImageReusesItsStoreAndOutlivesIt) {
  cv::Mat store;
  cv::Mat a = scratch_image(store, {40, 30}, CV_32S);
  ASSERT_EQ(a.size(), cv::Size(40, 30));
  EXPECT_EQ(a.type(), CV_32S);
  EXPECT_TRUE(a.isContinuous());
  EXPECT_EQ(store.total(), 1800u);  // 1.5 times the first request
  const uchar* memory = store.data;
  // Smaller or up to the store's size: the same memory, no allocation.
  cv::Mat b = scratch_image(store, {20, 50}, CV_32S);
  EXPECT_EQ(b.data, memory);
  EXPECT_EQ(b.size(), cv::Size(20, 50));
  EXPECT_TRUE(b.isContinuous());
  cv::Mat c = scratch_image(store, {45, 40}, CV_32S);
  EXPECT_EQ(c.data, memory);
  // Larger, or another type: a new store (the views handed out before keep the old memory alive).
  a.setTo(7);
  cv::Mat d = scratch_image(store, {60, 40}, CV_32S);
  EXPECT_NE(d.data, memory);
  EXPECT_EQ(cv::countNonZero(a != 7), 0);
  cv::Mat e = scratch_image(store, {10, 10}, CV_8UC1);
  EXPECT_EQ(store.type(), CV_8UC1);
  EXPECT_EQ(e.type(), CV_8UC1);
  // A view outlives its store.
  e.setTo(3);
  store.release();
  EXPECT_EQ(cv::countNonZero(e != 3), 0);
  EXPECT_TRUE(scratch_image(store, {0, 0}, CV_8UC1).empty());
  // OpenCV writes into a view of the right size and type without reallocating it.
  cv::Mat f = scratch_image(store, {16, 8}, CV_8UC1);
  const uchar* before = f.data;
  cv::compare(cv::Mat(8, 16, CV_8UC1, cv::Scalar(9)), 5, f, cv::CMP_GT);
  EXPECT_EQ(f.data, before);
  EXPECT_EQ(cv::countNonZero(f), 128);
}

// The traced outer border of each component is cv::findContours' (RETR_EXTERNAL, CHAIN_APPROX_NONE) contour of that
// component alone: the same points in the same order from the same start, whether the other components are in the
// mask or not. Speckle of every density (borders of single pixels, diagonal steps, one-pixel-wide spurs traced
// out and back), blobs cut by every image border, a one-row and a one-column mask, an all-on mask, a lone pixel.
TEST(BinaryOps, TheOuterBorderFromTheFirstPixelIsFindContoursExternalContour) {
  cv::RNG rng(41);
  std::vector<cv::Mat> masks = speckle_masks(rng, 60, {180, 140}, 3);
  masks.push_back(cv::Mat(1, 77, CV_8UC1, cv::Scalar(255)));
  masks.push_back(cv::Mat(65, 1, CV_8UC1, cv::Scalar(255)));
  masks.push_back(cv::Mat(40, 50, CV_8UC1, cv::Scalar(255)));
  cv::Mat lone = cv::Mat::zeros(9, 9, CV_8UC1);
  lone.at<uchar>(4, 4) = 255;
  masks.push_back(lone);
  RunComponents rc;
  int traced = 0, long_ones = 0;
  for (std::size_t t = 0; t < masks.size(); ++t) {
    SCOPED_TRACE("mask " + std::to_string(t));
    const cv::Mat& m = masks[t];
    rc.build(m);
    for (std::size_t c = 0; c < rc.comps.size(); ++c) {
      const RunComponents::Component& k = rc.comps[c];
      cv::Mat alone;
      rc.paint(static_cast<int>(c), alone, m.size());
      std::vector<std::vector<cv::Point>> found;
      cv::findContours(alone, found, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      ASSERT_EQ(found.size(), 1u);
      const cv::Point origin(3, -7);
      std::vector<cv::Point> expected = found[0];
      for (cv::Point& q : expected) q += origin;
      ASSERT_EQ(outer_border(alone, {k.first_x, k.y0}, origin), expected) << "component " << c;
      ASSERT_EQ(outer_border(m, {k.first_x, k.y0}, origin), expected) << "component " << c << " among the others";
      ++traced;
      if (found[0].size() > 200) ++long_ones;
    }
  }
  EXPECT_GT(traced, 5000);
  EXPECT_GT(long_ones, 20);
}

// OuterContours is cv::findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE): the same contours, points and order, on
// speckle and blobs, outlines with islands inside (not outer: left out by both), random regions of interest and
// origins, one object reused for every call (fewer contours than the call before, larger and smaller regions), and
// the longest contour the same with and without a kept scratch.
TEST(BinaryOps, OuterContoursAreFindContoursExternalOnes) {
  cv::RNG rng(57);
  std::vector<cv::Mat> masks = speckle_masks(rng, 80, {220, 160}, 2);
  cv::Mat nested = cv::Mat::zeros(60, 80, CV_8UC1);
  cv::rectangle(nested, {5, 5}, {70, 50}, cv::Scalar(255), 3);
  cv::circle(nested, {35, 28}, 8, cv::Scalar(255), cv::FILLED);  // an island in the ring's hole
  cv::circle(nested, {76, 56}, 2, cv::Scalar(255), cv::FILLED);
  masks.push_back(nested);
  masks.push_back(cv::Mat(1, 77, CV_8UC1, cv::Scalar(9)));  // on pixels that are not 255
  masks.push_back(cv::Mat(65, 1, CV_8UC1, cv::Scalar(255)));
  masks.push_back(cv::Mat::zeros(30, 40, CV_8UC1));
  masks.push_back(cv::Mat(480, 640, CV_8UC1, cv::Scalar(255)));
  OuterContours kept;
  int calls = 0, contours = 0;
  for (std::size_t t = 0; t < masks.size(); ++t) {
    SCOPED_TRACE("mask " + std::to_string(t));
    const cv::Mat& m = masks[t];
    for (int k = 0; k < 4; ++k) {
      cv::Rect roi(0, 0, m.cols, m.rows);
      if (k > 0) {
        const int x = rng.uniform(0, m.cols), y = rng.uniform(0, m.rows);
        roi = cv::Rect(x, y, rng.uniform(1, m.cols - x + 1), rng.uniform(1, m.rows - y + 1));
      }
      const cv::Point origin = k % 2 ? cv::Point(rng.uniform(-20, 20), rng.uniform(-20, 20)) : cv::Point(0, 0);
      std::vector<std::vector<cv::Point>> expected;
      cv::findContours(m(roi), expected, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, roi.tl() + origin);
      const auto got = kept.find(m, roi, origin);
      ASSERT_EQ(got.size(), expected.size()) << "roi " << roi;
      for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << "roi " << roi << ", contour " << i;
      std::vector<cv::Point> longest;
      for (auto& c : expected)
        if (c.size() > longest.size()) longest = c;
      EXPECT_EQ(largest_outer_contour(m, roi, origin, &kept), longest);
      EXPECT_EQ(largest_outer_contour(m, roi, origin), longest);
      ++calls;
      contours += static_cast<int>(expected.size());
    }
  }
  EXPECT_TRUE(kept.find(masks[0], cv::Rect(3, 3, 0, 5)).empty());
  const OuterContours copy = kept;  // a fresh one, which works
  EXPECT_EQ(OuterContours(copy).find(nested, {0, 0, 80, 60}).size(), 2u);
  EXPECT_GT(calls, 300);
  EXPECT_GT(contours, 5000);
}

// chamfer_distance_5x5 is cv::distanceTransform(DIST_L2, DIST_MASK_5) value for value: speckle, blobs, a mask with a
// single off pixel, one row, one column, one pixel, an off border (the palm's padded crops), sizes that shrink and
// grow with one kept buffer, into a scratch view.
TEST(BinaryOps, TheChamferDistanceIsDistanceTransformsFiveByFive) {
  cv::RNG rng(61);
  std::vector<cv::Mat> masks = speckle_masks(rng, 60, {200, 150}, 3);
  cv::Mat one_off(120, 90, CV_8UC1, cv::Scalar(255));
  one_off.at<uchar>(77, 13) = 0;
  masks.push_back(one_off);
  masks.push_back(cv::Mat(1, 50, CV_8UC1, cv::Scalar(255)).clone());
  masks.back().at<uchar>(0, 0) = 0;
  cv::Mat col(70, 1, CV_8UC1, cv::Scalar(255));
  col.at<uchar>(69, 0) = 0;
  masks.push_back(col);
  masks.push_back(cv::Mat::zeros(1, 1, CV_8UC1));
  cv::Mat blob = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::ellipse(blob, {300, 260}, {200, 150}, 20, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::Mat padded;
  cv::copyMakeBorder(blob(cv::Rect(100, 110, 400, 300)), padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  masks.push_back(blob);
  masks.push_back(padded);
  cv::Mat temp, store;
  int pixels = 0;
  for (std::size_t t = 0; t < masks.size(); ++t) {
    SCOPED_TRACE("mask " + std::to_string(t));
    const cv::Mat& m = masks[t];
    if (cv::countNonZero(m) == static_cast<int>(m.total())) continue;  // no off pixel: "far" differs by version
    cv::Mat expected;
    cv::distanceTransform(m, expected, cv::DIST_L2, cv::DIST_MASK_5);
    cv::Mat got = scratch_image(store, m.size(), CV_32F);
    const uchar* before = got.data;
    chamfer_distance_5x5(m, got, temp);
    EXPECT_EQ(got.data, before);  // written in place
    ASSERT_EQ(got.size(), expected.size());
    ASSERT_EQ(got.type(), CV_32F);
    ASSERT_EQ(std::memcmp(got.clone().data, expected.data, expected.total() * sizeof(float)), 0);
    cv::Mat fresh, fresh_temp;
    chamfer_distance_5x5(m, fresh, fresh_temp);
    ASSERT_EQ(cv::countNonZero(fresh != expected), 0);
    pixels += static_cast<int>(m.total());
  }
  EXPECT_GT(pixels, 500000);
}

namespace {
// Everything region_gate_p1 gives, compared with the whole-image labelling's: exactly (the centroid too).
void expect_same_as_labelled(const cv::Mat& m, const GateP1Params& p, const std::string& what) {
  SCOPED_TRACE(what);
  cv::Mat h1, h2;
  HandRegions r1, r2;
  region_gate_p1(m, p, h1, r1);
  region_gate_p1_labelled(m, p, h2, r2);
  ASSERT_EQ(r1.reject_reason, r2.reject_reason);
  EXPECT_EQ(r1.image_size, r2.image_size);
  EXPECT_EQ(cv::countNonZero(h1 != h2), 0);
  ASSERT_EQ(r1.regions.size(), r2.regions.size());
  for (std::size_t i = 0; i < r1.regions.size(); ++i) {
    EXPECT_EQ(r1.regions[i].box, r2.regions[i].box);
    EXPECT_EQ(r1.regions[i].area, r2.regions[i].area);
    EXPECT_EQ(r1.regions[i].centroid.x, r2.regions[i].centroid.x);
    EXPECT_EQ(r1.regions[i].centroid.y, r2.regions[i].centroid.y);
    EXPECT_EQ(r1.regions[i].contour, r2.regions[i].contour);
  }
}
}  // namespace

// The gating (the components as runs) against the whole-image labelling and stats pass on random masks of every kind: speckle of every density
// (Otsu's worst case merges most of the frame), blobs on and off the border, rings holding larger blobs, ties.
TEST(RegionGateP1, LargeRegionStatsAreTheLabellingsOnRandomMasks) {
  cv::RNG rng(17);
  int accepted = 0, rejected = 0;
  for (int t = 0; t < 300; ++t) {
    const cv::Size size = t % 3 == 0 ? cv::Size(320, 240) : t % 3 == 1 ? cv::Size(160, 120) : cv::Size(97, 131);
    cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
    const int kind = t % 5;
    if (kind == 0 || kind == 4) {
      cv::Mat noise(size, CV_8UC1);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
      m = noise > rng.uniform(60, 250);
      if (kind == 4) cv::morphologyEx(m, m, cv::MORPH_CLOSE, cv::Mat::ones(3, 3, CV_8U));
    }
    const int blobs = rng.uniform(0, 6);
    for (int b = 0; b < blobs; ++b) {
      const cv::Point c(rng.uniform(-10, size.width + 10), rng.uniform(-10, size.height + 10));
      const cv::Size ax(rng.uniform(3, size.width / 3), rng.uniform(3, size.height / 2));
      if (kind == 2) {  // a ring, sometimes with a bigger blob in its hole
        cv::ellipse(m, c, ax, rng.uniform(0, 180), 0, 360, cv::Scalar(255), rng.uniform(1, 4));
        if (ax.width > 8 && ax.height > 8) cv::ellipse(m, c, ax - cv::Size(6, 6), 0, 0, 360, cv::Scalar(255), cv::FILLED);
      } else {
        cv::ellipse(m, c, ax, rng.uniform(0, 180), 0, 360, cv::Scalar(kind == 3 ? 0 : 255), cv::FILLED);
      }
    }
    for (const char* border : {"ignore", "keep"}) {
      GateP1Params p;
      p.border = border;
      if (t % 7 == 0) p.min_area_ratio = 0;
      if (t % 11 == 0) p.aspect_min = 0.2, p.aspect_max = 8;
      expect_same_as_labelled(m, p, "mask " + std::to_string(t) + ", border " + border);
      cv::Mat h;
      HandRegions r;
      region_gate_p1(m, p, h, r);
      (r.reject_reason.empty() ? accepted : rejected)++;
    }
  }
  // Both outcomes were exercised, many times.
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 100);
}

TEST(RegionGateP1, TiesNestedRegionsAndManyLargeOnesAreTheLabellingsToo) {
  // Two equal rectangles that both pass, in one row of 2 x 2 blocks with the lower one further left: the labelling's
  // order picks one (not the runs' raster order), and so must region_gate_p1.
  cv::Mat m = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::rectangle(m, cv::Rect(200, 20, 40, 60), cv::Scalar(255), cv::FILLED);
  cv::rectangle(m, cv::Rect(30, 21, 40, 60), cv::Scalar(255), cv::FILLED);
  expect_same_as_labelled(m, {}, "tie");
  // Concentric rings: each a region inside another's hole.
  cv::Mat rings = cv::Mat::zeros(240, 320, CV_8UC1);
  for (int r = 118; r > 10; r -= 4) cv::circle(rings, {160, 120}, r, cv::Scalar(255), 2);
  expect_same_as_labelled(rings, {}, "rings");
  GateP1Params tiny;
  tiny.min_area_ratio = 0.005;  // most rings are large enough
  expect_same_as_labelled(rings, tiny, "rings, many large");
  // Twelve large squares, one of them taller (the only one in the aspect window).
  cv::Mat grid = cv::Mat::zeros(240, 320, CV_8UC1);
  for (int i = 0; i < 12; ++i) cv::rectangle(grid, cv::Rect(5 + 78 * (i % 4), 5 + 78 * (i / 4), 60, i == 6 ? 70 : 40), cv::Scalar(255), cv::FILLED);
  expect_same_as_labelled(grid, {}, "grid");
  EXPECT_EQ(gate(grid).regions.at(0).box, cv::Rect(161, 83, 60, 70));
  // A thin ring around a larger filled disc: the disc (a top-level contour inside the ring's hole) is the hand.
  cv::Mat nest = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::circle(nest, {160, 120}, 100, cv::Scalar(255), 1);
  cv::circle(nest, {160, 120}, 60, cv::Scalar(255), cv::FILLED);
  HandRegions r = gate(nest);
  ASSERT_TRUE(r.reject_reason.empty());
  EXPECT_EQ(r.regions[0].box, cv::Rect(100, 60, 121, 121));
  expect_same_as_labelled(nest, {}, "nest");
}
