#include "region_gate_p1_node.hpp"

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"

namespace gf {

void region_gate_p1_labelled(const cv::Mat& skin, const GateP1Params& p, cv::Mat& hand, HandRegions& regions,
                             GateScratch* s) {
  regions = HandRegions();
  regions.image_size = skin.size();
  GateScratch local;
  GateScratch& b = s ? *s : local;
  cv::Mat &labels = b.labels, &stats = b.stats, &centroids = b.centroids;
  const int n = components_with_stats(skin, labels, stats, centroids);  // = cv::connectedComponentsWithStats
  zero_mask(hand, skin.size());
  if (n <= 1) {
    regions.reject_reason = "no_skin";
    return;
  }
  const double min_area = p.min_area_ratio * static_cast<double>(skin.total());
  // The gates in order; the reason is the gate after which nothing was left.
  int best = 0;
  bool any_big = false, any_shaped = false;
  for (int i = 1; i < n; ++i) {
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < min_area) continue;
    any_big = true;
    const double k = static_cast<double>(h) / w;
    if (k < p.aspect_min || k > p.aspect_max) continue;
    any_shaped = true;
    const bool touches = x == 0 || y == 0 || x + w == skin.cols || y + h == skin.rows;
    if (touches && p.ignores_border()) continue;
    if (!best || area > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  }
  if (!best) {
    regions.reject_reason = !any_big ? "too_small" : !any_shaped ? "aspect" : "touches_border";
    return;
  }
  cv::compare(labels, cv::Scalar(best), hand, cv::CMP_EQ);
  HandRegion r;
  r.box = cv::Rect(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
                   stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
  r.area = stats.at<int>(best, cv::CC_STAT_AREA);
  r.centroid = cv::Point2d(centroids.at<double>(best, 0), centroids.at<double>(best, 1));
  r.contour = largest_outer_contour(hand, r.box, {0, 0}, &b.contours);
  regions.regions.push_back(std::move(r));
}

// The components as runs (RunComponents: one word-wise scan of the mask and a step per run, instead of a label per
// pixel and a stats pass over the labels), the gates on their areas and boxes, the winner painted from its runs and
// its contour traced from its first pixel. The result is the whole-image labelling's (region_gate_p1_labelled)
// exactly: the same areas, boxes, exact coordinate sums and contour, and where two regions that pass tie for the
// largest area, the labelling's order decides, so that case is handed to the labelled version. Earlier versions
// labelled every pixel (cv::connectedComponents), then counted; a contour-based search (findContours) was faster on
// clean masks but 10-70 ms on speckled ones (tens of thousands of borders).
void region_gate_p1(const cv::Mat& skin, const GateP1Params& p, cv::Mat& hand, HandRegions& regions, GateScratch* s) {
  regions = HandRegions();
  regions.image_size = skin.size();
  GateScratch local;
  GateScratch& b = s ? *s : local;
  RunComponents& rc = b.runs;
  rc.build(skin);
  if (rc.comps.empty()) {
    zero_mask(hand, skin.size());
    regions.reject_reason = "no_skin";
    return;
  }
  const double min_area = p.min_area_ratio * static_cast<double>(skin.total());
  // The gates in order, as region_gate_p1_labelled; the reason is the gate after which nothing was left.
  int best = -1;
  bool any_big = false, any_shaped = false, tie = false;
  for (std::size_t i = 0; i < rc.comps.size(); ++i) {
    const RunComponents::Component& c = rc.comps[i];
    if (c.area < min_area) continue;
    any_big = true;
    const cv::Rect box = c.box();
    const double k = static_cast<double>(box.height) / box.width;
    if (k < p.aspect_min || k > p.aspect_max) continue;
    any_shaped = true;
    const bool touches = box.x == 0 || box.y == 0 || box.br().x == skin.cols || box.br().y == skin.rows;
    if (touches && p.ignores_border()) continue;
    if (best < 0 || c.area > rc.comps[static_cast<std::size_t>(best)].area) {
      best = static_cast<int>(i);
      tie = false;
    } else if (c.area == rc.comps[static_cast<std::size_t>(best)].area) {
      tie = true;
    }
  }
  if (best < 0) {
    zero_mask(hand, skin.size());
    regions.reject_reason = !any_big ? "too_small" : !any_shaped ? "aspect" : "touches_border";
    return;
  }
  if (tie) return region_gate_p1_labelled(skin, p, hand, regions, &b);
  const RunComponents::Component& c = rc.comps[static_cast<std::size_t>(best)];
  rc.paint(best, hand, skin.size());
  HandRegion r;
  r.box = c.box();
  r.area = c.area;
  // Exact integer sums divided once: the same doubles as the labelling's per-pixel sums.
  r.centroid = cv::Point2d(static_cast<double>(c.sum_x) / c.area, static_cast<double>(c.sum_y) / c.area);
  // The region's one outer border, traced from its first pixel: findContours' contour of the painted mask, without
  // its copy and scan of the whole box (0.6-0.9 ms on a merged 640 x 480 region).
  r.contour = outer_border(hand, {c.first_x, c.y0});
  regions.regions.push_back(std::move(r));
}

const ParamSchema<GateP1Params>& GateP1Params::schema() {
  static const auto s = ParamSchema<GateP1Params>::build([](auto& d) {
    d.field(&GateP1Params::min_area_ratio, "min_area_ratio", "drop regions smaller than this share of the image").range(0, 1);
    d.field(&GateP1Params::aspect_min, "aspect_min", "smallest height/width ratio").above(0).at_most(100);
    d.field(&GateP1Params::aspect_max, "aspect_max", "largest height/width ratio").above(0).at_most(100);
    d.choice(&GateP1Params::border, "border", {"ignore", "keep"}, "regions touching the image border: ignore (paper) or keep");
  });
  return s;
}

NodeSpec RegionGateP1Node::spec() {
  NodeSpec s;
  s.type = "RegionGateP1";
  s.summary = "P1 gating: regions >= 2% of the image, height/width in [0.7, 3.0], border regions ignored or kept";
  s.doc = "Pipeline P1's hand region step. The largest region that passes is the hand; its outer contour is traced. "
          "Rejects with no_skin, too_small, aspect or touches_border (the gate that removed the last candidates).";
  s.input(kMask).output(kHand).output(kRegions).params_from(GateP1Params::schema());
  s.example = "- id: gate\n  type: RegionGateP1\n  params: {border: keep}\n  inputs: {MASK: skin}\n  outputs: {MASK: hand, REGIONS: regions}";
  return s;
}

Status RegionGateP1Node::open(const Params& p) {
  p_ = GateP1Params::schema().read(p);
  if (p_.aspect_min > p_.aspect_max) return Status::error("aspect_min must not exceed aspect_max");
  return Status::ok();
}

Status RegionGateP1Node::process(ProcessContext& ctx) {
  const cv::Mat& skin = ctx.in(kMask).mask;
  Mask hand;
  hand.mask = hands_.get(skin.size(), CV_8UC1);
  HandRegions regions;
  region_gate_p1(skin, p_, hand.mask, regions, &scratch_);
  ctx.emit(kHand, std::move(hand));
  ctx.emit(kRegions, std::move(regions));
  return Status::ok();
}

}  // namespace gf
