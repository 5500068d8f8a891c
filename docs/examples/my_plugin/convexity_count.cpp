#include "convexity_count.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "gf/plugin.hpp"

namespace my_plugin {

const gf::ParamSchema<ConvexityParams>& ConvexityParams::schema() {
  static const auto s = gf::ParamSchema<ConvexityParams>::build([](auto& d) {
    d.field(&ConvexityParams::min_depth, "min_depth", "a gap is deeper than this share of the box height").open_range(0, 1);
    d.field(&ConvexityParams::max_angle, "max_angle", "a gap's angle between its two fingers is below this (deg)").open_range(0, 180);
    d.field(&ConvexityParams::one_ratio, "one_ratio", "no gap: 1 finger if box height/width is above this, else 0").above(0);
  });
  return s;
}

gf::NodeSpec ConvexityFingerCount::spec() {
  gf::NodeSpec s;
  s.type = "ConvexityFingerCount";
  s.summary = "Fingers from the convexity defects of the hand contour (an example plugin)";
  s.input(kRegions).output(kFeatures).params_from(ConvexityParams::schema());
  s.example = "- id: count\n  type: ConvexityFingerCount\n  inputs: {REGIONS: p1.regions}\n  outputs: {FEATURES: cf}";
  return s;
}

gf::Status ConvexityFingerCount::open(const gf::Params& p) {
  p_ = ConvexityParams::schema().read(p);
  return gf::Status::ok();
}

gf::Status ConvexityFingerCount::process(gf::ProcessContext& ctx) {
  const gf::HandRegions& in = ctx.in(kRegions);
  gf::Features f;
  f.names = {"fingers", "gaps"};
  if (!in.reject_reason.empty() || in.regions.empty() || in.regions.front().contour.size() < 4) {
    f.values = {0, 0};
    f.reject_reason = in.reject_reason.empty() ? "no_region" : in.reject_reason;
    ctx.emit(kFeatures, std::move(f));
    return gf::Status::ok();
  }
  const gf::HandRegion& r = in.regions.front();
  std::vector<int> hull;
  cv::convexHull(r.contour, hull, false, false);
  std::vector<cv::Vec4i> defects;
  if (hull.size() > 3) cv::convexityDefects(r.contour, hull, defects);
  int gaps = 0;
  for (const auto& d : defects) {
    const cv::Point a = r.contour[static_cast<std::size_t>(d[0])], b = r.contour[static_cast<std::size_t>(d[1])];
    const cv::Point c = r.contour[static_cast<std::size_t>(d[2])];
    const double depth = d[3] / 256.0;
    const double la = std::hypot(a.x - c.x, a.y - c.y), lb = std::hypot(b.x - c.x, b.y - c.y);
    const double cosang = ((a.x - c.x) * (b.x - c.x) + (a.y - c.y) * (b.y - c.y)) / std::max(1e-9, la * lb);
    const double angle = std::acos(std::clamp(cosang, -1.0, 1.0)) * 180.0 / M_PI;
    if (depth > p_.min_depth * r.box.height && angle < p_.max_angle) {
      ++gaps;
      f.points.emplace_back(static_cast<float>(a.x), static_cast<float>(a.y));
    }
  }
  const double ratio = r.box.width > 0 ? static_cast<double>(r.box.height) / r.box.width : 0;
  const int fingers = gaps > 0 ? std::min(5, gaps + 1) : (ratio > p_.one_ratio ? 1 : 0);
  f.values = {static_cast<double>(fingers), static_cast<double>(gaps)};
  ctx.emit(kFeatures, std::move(f));
  return gf::Status::ok();
}

}  // namespace my_plugin

// The plugin's entry point: the node types it registers.
static void register_nodes(gf::Registrar& r) { r.add<my_plugin::ConvexityFingerCount>(); }
GF_PLUGIN("my_plugin", "1.0.0", register_nodes)
