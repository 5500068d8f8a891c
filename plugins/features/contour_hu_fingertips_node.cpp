#include "contour_hu_fingertips_node.hpp"

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace gf {

std::array<double, 7> contour_hu(const std::vector<cv::Point>& c, bool boundary) {
  cv::Moments m;
  if (boundary) {
    // Raw moments of the contour pixels, each of unit mass (line moments, not the enclosed area's).
    double s[10] = {0};
    for (const cv::Point& p : c) {
      const double x = p.x, y = p.y;
      s[0] += 1;
      s[1] += x;
      s[2] += y;
      s[3] += x * x;
      s[4] += x * y;
      s[5] += y * y;
      s[6] += x * x * x;
      s[7] += x * x * y;
      s[8] += x * y * y;
      s[9] += y * y * y;
    }
    m = cv::Moments(s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8], s[9]);
    // A curve's mass grows with its length, not its area: the scale-invariant normalisation of boundary moments
    // (Chen 1993) is eta_pq = mu_pq / mu00^(p+q+1), where OpenCV's nu (for regions) divides by m00^((p+q)/2+1).
    if (m.m00 > 0) {
      const double m2 = std::pow(m.m00, 3), m3 = std::pow(m.m00, 4);
      m.nu20 = m.mu20 / m2;
      m.nu11 = m.mu11 / m2;
      m.nu02 = m.mu02 / m2;
      m.nu30 = m.mu30 / m3;
      m.nu21 = m.mu21 / m3;
      m.nu12 = m.mu12 / m3;
      m.nu03 = m.mu03 / m3;
    }
  } else {
    m = cv::moments(c);
  }
  std::array<double, 7> hu{};
  if (m.m00 != 0) cv::HuMoments(m, hu.data());
  return hu;
}

std::vector<cv::Point> contour_corners(const std::vector<cv::Point>& c) {
  std::vector<cv::Point> out;
  if (c.empty()) return out;
  out.reserve(c.size());  // a speckled region's border turns at most of its points
  out.push_back(c.front());
  for (std::size_t i = 1; i + 1 < c.size(); ++i) {
    const cv::Point d = c[i] - c[i - 1];
    if (d != c[i + 1] - c[i] || std::abs(d.x) > 1 || std::abs(d.y) > 1) out.push_back(c[i]);
  }
  if (c.size() > 1) out.push_back(c.back());
  return out;
}

std::vector<cv::Point> hull_vertices(const std::vector<cv::Point>& c, const cv::Rect& box) {
  // Only a row's leftmost and rightmost points can be vertices of the hull: any point between them lies on the
  // segment joining them. cv::convexHull keeps no point that lies on an edge, so the hull of these points has the
  // same vertices, from a sort of two points a row instead of every contour point.
  std::vector<int> lo(static_cast<std::size_t>(box.height), std::numeric_limits<int>::max());
  std::vector<int> hi(static_cast<std::size_t>(box.height), std::numeric_limits<int>::min());
  for (const cv::Point& q : c) {
    const auto r = static_cast<std::size_t>(q.y - box.y);
    lo[r] = std::min(lo[r], q.x);
    hi[r] = std::max(hi[r], q.x);
  }
  std::vector<cv::Point> ends;
  ends.reserve(2 * lo.size());
  for (std::size_t r = 0; r < lo.size(); ++r) {
    if (lo[r] > hi[r]) continue;
    ends.emplace_back(lo[r], box.y + static_cast<int>(r));
    if (hi[r] != lo[r]) ends.emplace_back(hi[r], box.y + static_cast<int>(r));
  }
  std::vector<cv::Point> hull;
  cv::convexHull(ends, hull, false, true);
  return hull;
}

bool FilledContour::build(const std::vector<cv::Point>& c, const cv::Rect& box) {
  box_ = box;
  const std::size_t n = c.size(), h = static_cast<std::size_t>(box.height);
  pix_at_.assign(h + 1, 0);
  cross_at_.assign(h + 1, 0);
  // Counting sort by row: first the counts (at row + 1), then the offsets, then the xs.
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point a = c[i], b = c[i + 1 == n ? 0 : i + 1];
    if (std::abs(b.x - a.x) > 1 || std::abs(b.y - a.y) > 1) return false;
    ++pix_at_[static_cast<std::size_t>(a.y - box.y) + 1];
    if (a.y != b.y) ++cross_at_[static_cast<std::size_t>(std::min(a.y, b.y) - box.y) + 1];
  }
  for (std::size_t r = 0; r < h; ++r) {
    pix_at_[r + 1] += pix_at_[r];
    cross_at_[r + 1] += cross_at_[r];
  }
  pix_.resize(static_cast<std::size_t>(pix_at_[h]));
  cross_.resize(static_cast<std::size_t>(cross_at_[h]));
  pix_fill_.assign(pix_at_.begin(), pix_at_.end() - 1);
  cross_fill_.assign(cross_at_.begin(), cross_at_.end() - 1);
  std::vector<int> &pix_fill = pix_fill_, &cross_fill = cross_fill_;  // each row's next free slot
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point a = c[i], b = c[i + 1 == n ? 0 : i + 1];
    pix_[static_cast<std::size_t>(pix_fill[static_cast<std::size_t>(a.y - box.y)]++)] = a.x;
    if (a.y != b.y) {
      const cv::Point up = a.y < b.y ? a : b;
      cross_[static_cast<std::size_t>(cross_fill[static_cast<std::size_t>(up.y - box.y)]++)] = up.x;
    }
  }
  return true;
}

bool FilledContour::contains(cv::Point p) const {
  if (!box_.contains(p)) return false;
  const auto r = static_cast<std::size_t>(p.y - box_.y);
  for (int i = pix_at_[r]; i < pix_at_[r + 1]; ++i)
    if (pix_[static_cast<std::size_t>(i)] == p.x) return true;
  // Not on the contour, so no crossing of this row is at p.x: the parity of those left of it decides.
  bool odd = false;
  for (int i = cross_at_[r]; i < cross_at_[r + 1]; ++i) odd ^= cross_[static_cast<std::size_t>(i)] < p.x;
  return odd;
}

std::vector<cv::Point2f> fingertips(const std::vector<cv::Point>& c, const cv::Point2d& centroid,
                                    const cv::Size& image, const HuTipParams& p, cv::Mat* raster,
                                    FingertipScratch* scratch) {
  std::vector<cv::Point2f> tips;
  const int n = static_cast<int>(c.size());
  if (n < 12) return tips;
  const int k = std::max(3, static_cast<int>(std::lround(p.k_ratio * n)));
  const double cos_min = std::cos(p.angle_max_deg * CV_PI / 180.0);
  std::vector<double> local_cosv;
  std::vector<double>& cosv = scratch ? scratch->cosv : local_cosv;
  cosv.assign(static_cast<std::size_t>(n), -2);
  // The "chord midpoint inside" test reads the filled contour: for a traced contour its rows' crossings
  // (FilledContour), otherwise a raster filled once over its box. Either is a lookup instead of a pointPolygonTest
  // over every contour point (O(n) per sharp point).
  const cv::Rect box = cv::boundingRect(c);
  FilledContour local_rows;
  FilledContour& rows = scratch ? scratch->rows : local_rows;
  if (scratch && !raster) raster = &scratch->raster;
  const bool traced = rows.build(c, box);
  cv::Mat inside;
  if (!traced) {
    cv::Mat local;
    cv::Mat& buf = raster ? *raster : local;
    // A kept buffer grows to the largest box seen; this box is its top-left part.
    if (buf.rows < box.height || buf.cols < box.width || buf.type() != CV_8UC1)
      buf.create(std::max(buf.rows, box.height), std::max(buf.cols, box.width), CV_8UC1);
    inside = buf(cv::Rect(0, 0, box.width, box.height));
    inside.setTo(0);
    // The same pixels as cv::drawContours(FILLED, LINE_8) of the whole contour (both are OpenCV's CollectPolyEdges
    // and FillEdgeCollection), drawn from its corners only: fewer lines and edges.
    const std::vector<cv::Point> corners = contour_corners(c);
    const cv::Point* pts = corners.data();
    const int npts = static_cast<int>(corners.size());
    cv::fillPoly(inside, &pts, &npts, 1, cv::Scalar(255), cv::LINE_8, 0, -box.tl());
  }
  // k < n (k_ratio <= 0.5 and n >= 12), so the neighbours' indices wrap with one comparison each, not a division.
  for (int i = 0, back = n - k, ahead = k; i < n; ++i, back = back + 1 == n ? 0 : back + 1, ahead = ahead + 1 == n ? 0 : ahead + 1) {
    const cv::Point pb = c[static_cast<std::size_t>(back)], pa = c[static_cast<std::size_t>(ahead)];
    const cv::Point a = pb - c[static_cast<std::size_t>(i)];
    const cv::Point b = pa - c[static_cast<std::size_t>(i)];
    // Most of a contour is nearly straight (a and b opposed): a non-positive dot product is an angle of 90 degrees
    // or more, not sharp whenever angle_max is below 90, decided without the two square roots.
    if (cos_min > 0 && a.x * b.x + a.y * b.y <= 0) continue;
    const double na = std::hypot(a.x, a.y), nb = std::hypot(b.x, b.y);
    if (na == 0 || nb == 0) continue;
    const double cs = (a.x * b.x + a.y * b.y) / (na * nb);
    if (cs < cos_min) continue;
    // Convex: the chord's midpoint lies inside the hand (for a gap between fingers it lies outside).
    const cv::Point2f mid = 0.5f * cv::Point2f(pb + pa);
    const cv::Point mp(static_cast<int>(std::lround(mid.x)) - box.x, static_cast<int>(std::lround(mid.y)) - box.y);
    if (mp.x < 0 || mp.y < 0 || mp.x >= box.width || mp.y >= box.height) continue;
    if (traced ? !rows.contains(mp + box.tl()) : !inside.at<uchar>(mp)) continue;
    cosv[static_cast<std::size_t>(i)] = cs;
  }
  const std::vector<cv::Point> hull = hull_vertices(c, box);
  const double tol = p.hull_tolerance * std::hypot(box.width, box.height);
  // One candidate per run of sharp convex points (the sharpest), runs may wrap around the start.
  int start = 0;
  while (start < n && cosv[static_cast<std::size_t>(start)] > -2) ++start;
  if (start == n) return tips;  // every point sharp: not a hand
  const auto wrap = [n](int j) { return j >= n ? j - n : j; };  // start + step < 2n
  for (int step = 0; step < n;) {
    const int i = wrap(start + step);
    if (cosv[static_cast<std::size_t>(i)] <= -2) {
      ++step;
      continue;
    }
    int best = i, len = 0;
    while (step < n && cosv[static_cast<std::size_t>(wrap(start + step))] > -2) {
      const int j = wrap(start + step);
      if (cosv[static_cast<std::size_t>(j)] > cosv[static_cast<std::size_t>(best)]) best = j;
      ++step;
      ++len;
    }
    const cv::Point t = c[static_cast<std::size_t>(best)];
    if (t.y > centroid.y + p.wrist_margin * box.height) continue;  // the wrist side
    if (t.x <= 0 || t.y <= 0 || t.x >= image.width - 1 || t.y >= image.height - 1) continue;  // cut by the border
    double d = 1e18;
    for (const cv::Point& h : hull) d = std::min(d, cv::norm(h - t));
    if (d > tol) continue;
    // A tip whose sharp run was split in two is still one tip.
    bool dup = false;
    for (const auto& q : tips) dup = dup || cv::norm(q - cv::Point2f(static_cast<float>(t.x), static_cast<float>(t.y))) < 0.5 * tol;
    if (!dup) tips.emplace_back(static_cast<float>(t.x), static_cast<float>(t.y));
  }
  return tips;
}

Features contour_hu_fingertips(const HandRegions& regions, const HuTipParams& p, cv::Mat* raster,
                               FingertipScratch* scratch) {
  Features f;
  f.names = {"hu1", "hu2", "hu3", "hu4", "hu5", "hu6", "hu7", "fingertips"};
  f.values.assign(8, 0.0);
  if (!regions.reject_reason.empty() || regions.regions.empty() || regions.regions[0].contour.size() < 12) {
    f.reject_reason = !regions.reject_reason.empty() ? regions.reject_reason : "no_contour";
    return f;
  }
  const HandRegion& r = regions.regions.front();
  const auto hu = contour_hu(r.contour, p.boundary());
  for (int i = 0; i < 7; ++i) {
    const double h = hu[static_cast<std::size_t>(i)];
    f.values[static_cast<std::size_t>(i)] = p.log ? (h == 0 ? 0.0 : -std::copysign(1.0, h) * std::log10(std::abs(h))) : h;
  }
  f.points = fingertips(r.contour, r.centroid, regions.image_size, p, raster, scratch);
  f.values[7] = static_cast<double>(f.points.size());
  return f;
}

const ParamSchema<HuTipParams>& HuTipParams::schema() {
  static const auto s = ParamSchema<HuTipParams>::build([](auto& d) {
    using P = HuTipParams;
    d.choice(&P::moments, "moments", {"boundary", "region"}, "moments of the contour pixels or of the enclosed polygon");
    d.field(&P::log, "log", "log-scale the moments: -sign(h) log10|h|");
    d.field(&P::k_ratio, "k_ratio", "k of the k-cosine, as a share of the contour length").above(0).at_most(0.5);
    d.field(&P::angle_max_deg, "angle_max", "a tip's k-cosine angle is below this (degrees)").open_range(0, 180);
    d.field(&P::hull_tolerance, "hull_tolerance", "a tip lies this close to a hull vertex (share of the box diagonal)").range(0, 1);
    d.field(&P::wrist_margin, "wrist_margin", "tips may lie this share of the box height below the centroid").range(0, 1);
  });
  return s;
}

NodeSpec ContourHuFingertipsNode::spec() {
  NodeSpec s;
  s.type = "ContourHuFingertips";
  s.summary = "P1 features: 7 Hu moments of the hand contour + fingertip count (k-cosine, hull-confirmed)";
  s.doc = "Hu moments of the contour's pixels (boundary, as the paper, normalised by mu00^(p+q+1) so they are scale invariant) or of its polygon (region), log-scaled by "
          "default; fingertips = sharp convex k-cosine peaks confirmed by a hull vertex, above the centroid, off "
          "the image border. Features: hu1..hu7, fingertips; points = the tips.";
  s.input(kRegions).output(kFeatures).params_from(HuTipParams::schema());
  s.example = "- id: features\n  type: ContourHuFingertips\n  inputs: {REGIONS: regions}\n  outputs: {FEATURES: features}";
  return s;
}

Status ContourHuFingertipsNode::open(const Params& p) {
  p_ = HuTipParams::schema().read(p);
  return Status::ok();
}

Status ContourHuFingertipsNode::process(ProcessContext& ctx) {
  ctx.emit(kFeatures, contour_hu_fingertips(ctx.in(kRegions), p_, nullptr, &scratch_));
  return Status::ok();
}

}  // namespace gf
