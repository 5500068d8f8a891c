#include "region_gate_p2_node.hpp"

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"

namespace gf {

void region_gate_p2(const cv::Mat& skin, const GateP2Params& p, cv::Mat& hand, HandRegions& regions) {
  regions = HandRegions();
  regions.image_size = skin.size();
  cv::Mat filtered;
  binary_median(skin, filtered, p.median);
  const int min_area = static_cast<int>(std::ceil(p.min_area_ratio * static_cast<double>(skin.total())));
  int total = 0, kept = 0;
  const int area = largest_component(filtered, std::max(1, min_area), hand, total, kept);
  if (area == 0) {
    regions.reject_reason = total == 0 ? "no_skin" : "too_small";
    return;
  }
  if (p.morph_iterations > 0 && p.morph_kernel > 1) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(p.morph_kernel, p.morph_kernel));
    cv::dilate(hand, hand, k, cv::Point(-1, -1), p.morph_iterations);
    cv::erode(hand, hand, k, cv::Point(-1, -1), p.morph_iterations);
  }
  HandRegion r;
  const cv::Rect tight = scan_bounds(hand);
  r.box = cv::Rect(tight.x - p.margin, tight.y - p.margin, tight.width + 2 * p.margin, tight.height + 2 * p.margin) &
          cv::Rect(0, 0, skin.cols, skin.rows);
  const cv::Moments m = cv::moments(hand, true);
  r.area = m.m00;
  r.centroid = m.m00 > 0 ? cv::Point2d(m.m10 / m.m00, m.m01 / m.m00) : cv::Point2d(tight.x, tight.y);
  if (p.contour) r.contour = largest_outer_contour(hand, tight);
  regions.regions.push_back(std::move(r));
}

NodeSpec RegionGateP2Node::spec() {
  NodeSpec s;
  s.type = "RegionGateP2";
  s.summary = "P2 gating: median, drop regions < 6% of the image, dilate/erode, rectangle + 5 px margin";
  s.doc = "Pipeline P2's hand segmentation. The largest region that passes is the hand. Rejects with no_skin or "
          "too_small. The rectangle comes from row/column scans of the cleaned region, widened by margin.";
  s.input("MASK", PortType::Mask, "skin mask");
  s.output("MASK", PortType::Mask, "the hand region, cleaned");
  s.output("REGIONS", PortType::HandRegions, "rectangle (with margin), centroid, area; or the rejection");
  s.param(param_int("median", 5, "median filter size (odd; 1 = off)").range(1, 31));
  s.param(param_double("min_area_ratio", 0.06, "drop regions smaller than this share of the image").range(0, 1));
  s.param(param_int("morph_kernel", 5, "dilate/erode kernel size (elliptic)").range(1, 31));
  s.param(param_int("morph_iterations", 1, "dilate then erode this many times (0 = off)").range(0, 10));
  s.param(param_int("margin", 5, "pixels added to each side of the rectangle").range(0, 100));
  s.param(param_bool("contour", false, "also trace the region's outer contour (for overlays)"));
  s.example = "- id: gate\n  type: RegionGateP2\n  inputs: {MASK: skin}\n  outputs: {MASK: hand, REGIONS: regions}";
  return s;
}

Status RegionGateP2Node::open(const Params& p) {
  p_.median = p.get<int>("median");
  if (p_.median % 2 == 0) return Status::error("median must be odd, got " + std::to_string(p_.median));
  p_.min_area_ratio = p.get<double>("min_area_ratio");
  p_.morph_kernel = p.get<int>("morph_kernel");
  p_.morph_iterations = p.get<int>("morph_iterations");
  p_.margin = p.get<int>("margin");
  p_.contour = p.get<bool>("contour");
  return Status::ok();
}

Status RegionGateP2Node::process(ProcessContext& ctx) {
  Mask hand;
  HandRegions regions;
  region_gate_p2(ctx.in<Mask>("MASK").mask, p_, hand.mask, regions);
  ctx.emit("MASK", std::move(hand));
  ctx.emit("REGIONS", std::move(regions));
  return Status::ok();
}

}  // namespace gf
