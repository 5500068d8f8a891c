#include "pixel_transition_count_node.hpp"

#include <cmath>

namespace gf {

Features pixel_transition_count(const cv::Mat& hand, const HandRegions& regions, const TransitionParams& p) {
  Features f;
  f.names = {"fingers", "transitions", "centre_distance", "band_rows"};
  if (!regions.reject_reason.empty() || regions.regions.empty()) {
    f.reject_reason = regions.reject_reason.empty() ? "no_region" : regions.reject_reason;
    f.values = {0, 0, 0, 0};
    return f;
  }
  const HandRegion& r = regions.regions.front();
  const cv::Rect box = r.box & cv::Rect(0, 0, hand.cols, hand.rows);
  const int rows = std::max(1, static_cast<int>(std::ceil(p.band * box.height)));
  std::vector<int> count_rows(64, 0);  // count_rows[c] = rows whose count is exactly c
  std::vector<std::vector<cv::Point2f>> centres_at(64);
  for (int y = box.y; y < box.y + rows; ++y) {
    const uchar* m = hand.ptr<uchar>(y);
    int runs = 0, start = -1;
    std::vector<cv::Point2f> centres;
    for (int x = box.x; x <= box.x + box.width; ++x) {
      const bool on = x < box.x + box.width && m[x] != 0;
      if (on && start < 0) start = x;  // a 0->1 transition
      if (!on && start >= 0) {
        if (x - start >= p.min_run) {
          ++runs;
          centres.emplace_back(0.5f * static_cast<float>(start + x - 1), static_cast<float>(y));
        }
        start = -1;
      }
    }
    runs = std::min(runs, 63);
    ++count_rows[static_cast<std::size_t>(runs)];
    if (centres_at[static_cast<std::size_t>(runs)].empty()) centres_at[static_cast<std::size_t>(runs)] = centres;
  }
  // The largest count c reached (count >= c) by at least min_rows rows.
  int fingers = 0, at_least = 0;
  for (int c = 63; c >= 1; --c) {
    at_least += count_rows[static_cast<std::size_t>(c)];
    if (at_least >= std::min(p.min_rows, rows)) {
      fingers = c;
      break;
    }
  }
  if (fingers > 0) f.points = centres_at[static_cast<std::size_t>(fingers)];
  const cv::Point2d centre(box.x + box.width / 2.0, box.y + box.height / 2.0);
  const double dist = std::hypot(centre.x - r.centroid.x, centre.y - r.centroid.y);
  f.values = {static_cast<double>(fingers), 2.0 * fingers, dist, static_cast<double>(rows)};
  const double limit = p.scale_distance ? p.five_distance_ratio * box.height : p.five_distance;
  if (fingers == 5 && !(dist < limit)) f.reject_reason = "five_off_centre";
  return f;
}

const ParamSchema<TransitionParams>& TransitionParams::schema() {
  static const auto s = ParamSchema<TransitionParams>::build([](auto& d) {
    using P = TransitionParams;
    d.field(&P::band, "band", "top share of the rectangle that is scanned").above(0).at_most(1);
    d.field(&P::min_run, "min_run", "shortest run of hand pixels that counts as a finger").range(1, 100);
    d.field(&P::min_rows, "min_rows", "a count must be reached on at least this many rows").range(1, 100);
    d.field(&P::five_distance, "five_distance", "five needs centre-centroid distance below this (px)").range(0, 10000);
    d.field(&P::scale_distance, "scale_distance", "use five_distance_ratio x rectangle height instead");
    d.field(&P::five_distance_ratio, "five_distance_ratio", "with scale_distance: the threshold per pixel of height").range(0, 1);
  });
  return s;
}

NodeSpec PixelTransitionCountNode::spec() {
  NodeSpec s;
  s.type = "PixelTransitionCount";
  s.summary = "P2 finger count: 0->1 transitions along rows in the top 7/24 of the hand rectangle";
  s.doc = "fingers = the largest per-row count of 0->1 transitions (runs of at least min_run px) that at least "
          "min_rows rows of the band reach. Five also needs centre-centroid distance < five_distance (px), or "
          "< five_distance_ratio x rectangle height with scale_distance; else rejected as five_off_centre.";
  s.input(kMask).input(kRegions).output(kFeatures).params_from(TransitionParams::schema());
  s.example = "- id: count\n  type: PixelTransitionCount\n  inputs: {MASK: hand, REGIONS: regions}\n  outputs: {FEATURES: features}";
  return s;
}

Status PixelTransitionCountNode::open(const Params& p) {
  p_ = TransitionParams::schema().read(p);
  return Status::ok();
}

Status PixelTransitionCountNode::process(ProcessContext& ctx) {
  ctx.emit(kFeatures, pixel_transition_count(ctx.in(kMask).mask, ctx.in(kRegions), p_));
  return Status::ok();
}

}  // namespace gf
