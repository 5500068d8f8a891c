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
  r.contour = largest_outer_contour(hand, r.box);
  regions.regions.push_back(std::move(r));
}

// The same labels as the whole-image version (so the same label order breaks ties, and regions inside another's
// hole are found), but stats only where the gates need them: one pass counts each label's pixels, and only the
// labels of at least min_area pixels (a handful, where an Otsu mask has thousands of specks) get a box, from their
// own masks, and the winner its centroid. A contour-based search (findContours) was tried first: faster on clean
// masks, but 10-70 ms on speckled ones (tens of thousands of borders), where labelling stays near 1 ms.
void region_gate_p1(const cv::Mat& skin, const GateP1Params& p, cv::Mat& hand, HandRegions& regions, GateScratch* s) {
  regions = HandRegions();
  regions.image_size = skin.size();
  GateScratch local;
  GateScratch& b = s ? *s : local;
  cv::Mat& labels = b.labels;
  const int n = cv::connectedComponents(skin, labels, 8, CV_32S);
  if (n <= 1) {
    zero_mask(hand, skin.size());
    regions.reject_reason = "no_skin";
    return;
  }
  // Each label's pixel count: four interleaved counters, so runs of one label (the background's are long) do not
  // chain their increments through one memory cell.
  std::vector<int> counts(4 * static_cast<std::size_t>(n), 0);
  int* c0 = counts.data();
  int* c1 = c0 + n;
  int* c2 = c1 + n;
  int* c3 = c2 + n;
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    int x = 0;
    for (; x + 4 <= labels.cols; x += 4) {
      ++c0[l[x]];
      ++c1[l[x + 1]];
      ++c2[l[x + 2]];
      ++c3[l[x + 3]];
    }
    for (; x < labels.cols; ++x) ++c0[l[x]];
  }
  std::vector<int> area(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) area[static_cast<std::size_t>(i)] = c0[i] + c1[i] + c2[i] + c3[i];
  const double min_area = p.min_area_ratio * static_cast<double>(skin.total());
  std::vector<int> big_labels;
  for (int i = 1; i < n; ++i)
    if (area[static_cast<std::size_t>(i)] >= min_area) big_labels.push_back(i);
  if (big_labels.empty()) {
    zero_mask(hand, skin.size());
    regions.reject_reason = "too_small";
    return;
  }
  // Many large regions (each at least min_area): the whole-image stats pass costs less than a mask per region.
  if (big_labels.size() > 8) return region_gate_p1_labelled(skin, p, hand, regions, &b);
  // The gates in order, as region_gate_p1_labelled, each large label's box from its own mask.
  int best = 0;
  cv::Rect best_box;
  bool any_shaped = false;
  cv::Mat& m = b.region;
  for (int label : big_labels) {
    cv::compare(labels, cv::Scalar(label), m, cv::CMP_EQ);
    const cv::Rect box = cv::boundingRect(m);
    const double k = static_cast<double>(box.height) / box.width;
    if (k < p.aspect_min || k > p.aspect_max) continue;
    any_shaped = true;
    const bool touches = box.x == 0 || box.y == 0 || box.br().x == skin.cols || box.br().y == skin.rows;
    if (touches && p.ignores_border()) continue;
    if (!best || area[static_cast<std::size_t>(label)] > area[static_cast<std::size_t>(best)]) {
      best = label;
      best_box = box;
    }
  }
  if (!best) {
    zero_mask(hand, skin.size());
    regions.reject_reason = !any_shaped ? "aspect" : "touches_border";
    return;
  }
  if (best == big_labels.back()) {
    m.copyTo(hand);  // the last mask made is the winner's
  } else {
    cv::compare(labels, cv::Scalar(best), hand, cv::CMP_EQ);
  }
  // The centroid from the hand's moments: sums of whole numbers over a 0/1 mask (exact in a double), so m10 / m00
  // is the same double as a pixel-by-pixel sum gives.
  const cv::Moments mo = cv::moments(hand(best_box), true);
  const int a = area[static_cast<std::size_t>(best)];
  HandRegion r;
  r.box = best_box;
  r.area = a;
  r.centroid = cv::Point2d((mo.m10 + best_box.x * mo.m00) / a, (mo.m01 + best_box.y * mo.m00) / a);
  r.contour = largest_outer_contour(hand, r.box);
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
