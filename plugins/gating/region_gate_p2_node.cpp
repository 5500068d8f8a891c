#include "region_gate_p2_node.hpp"

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"

namespace gf {

void region_gate_p2(const cv::Mat& skin, const GateP2Params& p, cv::Mat& hand, HandRegions& regions, GateScratch* s) {
  regions = HandRegions();
  regions.image_size = skin.size();
  GateScratch local;
  GateScratch& b = s ? *s : local;
  cv::Mat& filtered = b.filtered;
  binary_median(skin, filtered, p.median, &b);
  const int min_area = static_cast<int>(std::ceil(p.min_area_ratio * static_cast<double>(skin.total())));
  int total = 0, kept = 0;
  const int area = largest_component(filtered, std::max(1, min_area), hand, total, kept, &b);
  if (area == 0) {
    regions.reject_reason = total == 0 ? "no_skin" : "too_small";
    return;
  }
  if (p.morph_iterations > 0 && p.morph_kernel > 1) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(p.morph_kernel, p.morph_kernel));
    cv::dilate(hand, b.morph, k, cv::Point(-1, -1), p.morph_iterations);
    cv::erode(b.morph, hand, k, cv::Point(-1, -1), p.morph_iterations);
  }
  HandRegion r;
  const cv::Rect tight = scan_bounds(hand);
  r.box = cv::Rect(tight.x - p.margin, tight.y - p.margin, tight.width + 2 * p.margin, tight.height + 2 * p.margin) &
          cv::Rect(0, 0, skin.cols, skin.rows);
  const cv::Moments m = cv::moments(hand, true);
  r.area = m.m00;
  r.centroid = m.m00 > 0 ? cv::Point2d(m.m10 / m.m00, m.m01 / m.m00) : cv::Point2d(tight.x, tight.y);
  if (p.contour) r.contour = largest_outer_contour(hand, tight, {0, 0}, &b.contours);
  regions.regions.push_back(std::move(r));
}

const ParamSchema<GateP2Params>& GateP2Params::schema() {
  static const auto s = ParamSchema<GateP2Params>::build([](auto& d) {
    using P = GateP2Params;
    d.field(&P::median, "median", "median filter size (odd; 1 = off)").range(1, 31);
    d.field(&P::min_area_ratio, "min_area_ratio", "drop regions smaller than this share of the image").range(0, 1);
    d.field(&P::morph_kernel, "morph_kernel", "dilate/erode kernel size (elliptic)").range(1, 31);
    d.field(&P::morph_iterations, "morph_iterations", "dilate then erode this many times (0 = off)").range(0, 10);
    d.field(&P::margin, "margin", "pixels added to each side of the rectangle").range(0, 100);
    d.field(&P::contour, "contour", "also trace the region's outer contour (for overlays)");
  });
  return s;
}

NodeSpec RegionGateP2Node::spec() {
  NodeSpec s;
  s.type = "RegionGateP2";
  s.summary = "P2 gating: median, drop regions < 6% of the image, dilate/erode, rectangle + 5 px margin";
  s.doc = "Pipeline P2's hand segmentation. The largest region that passes is the hand. Rejects with no_skin or "
          "too_small. The rectangle comes from row/column scans of the cleaned region, widened by margin.";
  s.input(kMask).output(kHand).output(kRegions).params_from(GateP2Params::schema());
  s.example = "- id: gate\n  type: RegionGateP2\n  inputs: {MASK: skin}\n  outputs: {MASK: hand, REGIONS: regions}";
  return s;
}

Status RegionGateP2Node::open(const Params& p) {
  p_ = GateP2Params::schema().read(p);
  if (p_.median % 2 == 0) return Status::error("median must be odd, got " + std::to_string(p_.median));
  return Status::ok();
}

Status RegionGateP2Node::process(ProcessContext& ctx) {
  const cv::Mat& skin = ctx.in(kMask).mask;
  Mask hand;
  hand.mask = hands_.get(skin.size(), CV_8UC1);
  HandRegions regions;
  region_gate_p2(skin, p_, hand.mask, regions, &scratch_);
  ctx.emit(kHand, std::move(hand));
  ctx.emit(kRegions, std::move(regions));
  return Status::ok();
}

}  // namespace gf
