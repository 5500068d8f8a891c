#pragma once
// RegionGateP1 — pipeline P1's region gating (NAO paper, hand region step): the 8-connected skin regions; drop
// those under `min_area_ratio` (2%) of the image; keep those whose height/width ratio K is in
// [aspect_min, aspect_max] = [0.7, 3.0]; regions touching the image border are ignored (`border: ignore`, as the
// paper) or kept (`border: keep` — on real photos the wrist or forearm usually enters from the image edge, so
// `ignore` rejects most of them). Of the regions that pass, the largest is the hand.
//
// A rejected frame says why, from the gate that removed the last candidates: `no_skin` (no skin pixel),
// `too_small`, `aspect`, `touches_border`.
//
// Inputs:  MASK (Mask)
// Outputs: MASK (Mask: the hand region), REGIONS (HandRegions: contour, box, centroid, area)
// Params:  min_area_ratio double [0, 1] = 0.02, aspect_min double = 0.7, aspect_max double = 3.0,
//          border ignore|keep = ignore
//
//   - id: gate
//     type: RegionGateP1
//     params: {border: keep}
//     inputs: {MASK: skin}
//     outputs: {MASK: hand, REGIONS: regions}
#include "binary_ops.hpp"
#include "gf/image_pool.hpp"
#include "gf/param_schema.hpp"

namespace gf {

/// The node's params and the algorithm's, declared once (the schema names, documents and bounds each member).
struct GateP1Params {
  double min_area_ratio = 0.02, aspect_min = 0.7, aspect_max = 3.0;
  std::string border = "ignore";  ///< ignore (paper) | keep
  bool ignores_border() const { return border == "ignore"; }
  static const ParamSchema<GateP1Params>& schema();
};

/// The whole step on one mask: the components found as runs (RunComponents), the gates on their areas and boxes.
/// `hand` gets every pixel written (a buffer of the right size is kept); `s`: buffers kept between frames.
void region_gate_p1(const cv::Mat& skin, const GateP1Params& p, cv::Mat& hand, HandRegions& regions, GateScratch* s = nullptr);
/// The same step by labelling the whole mask (cv::connectedComponentsWithStats): the same result always, slower on
/// speckled masks (stats of every speck). Tests compare the two.
void region_gate_p1_labelled(const cv::Mat& skin, const GateP1Params& p, cv::Mat& hand, HandRegions& regions,
                             GateScratch* s = nullptr);

class RegionGateP1Node : public Node {
 public:
  static constexpr In<Mask> kMask{"MASK", "skin mask"};
  static constexpr Out<Mask> kHand{"MASK", "the hand region"};
  static constexpr Out<HandRegions> kRegions{"REGIONS", "contour, box, centroid, area; or the rejection"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  GateP1Params p_;
  GateScratch scratch_;
  ImagePool hands_;
};

}  // namespace gf
