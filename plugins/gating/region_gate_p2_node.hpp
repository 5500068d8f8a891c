#pragma once
// RegionGateP2 — pipeline P2's region step (TurtleBot paper, hand segmentation): median filter of the skin mask,
// regions under `min_area_ratio` (6%) of the image dropped, dilation then erosion to fill holes and smooth the
// edge, and the bounding rectangle of the hand by row and column scans, widened by `margin` (5 px) on each side.
// When several regions pass, the largest is the hand. Emits the cleaned mask of that region and the hand region
// (rectangle, centroid, area; contour when `contour: true`), or a rejection: `no_skin` (no skin pixel at all) or
// `too_small` (no region large enough).
//
// The median is a box count (identical to cv::medianBlur on a 0/255 mask) and the components are labels only:
// the same masks as the naive calls, at about half the cost.
//
// Inputs:  MASK (Mask)
// Outputs: MASK (Mask: the hand region, cleaned), REGIONS (HandRegions)
// Params:  median int [1, 31] = 5 (odd; 1 = off), min_area_ratio double [0, 1] = 0.06, morph_kernel int [1, 31] = 5,
//          morph_iterations int [0, 10] = 1, margin int [0, 100] = 5, contour bool = false
//
//   - id: gate
//     type: RegionGateP2
//     inputs: {MASK: skin}
//     outputs: {MASK: hand, REGIONS: regions}
#include "binary_ops.hpp"
#include "gf/image_pool.hpp"
#include "gf/param_schema.hpp"

namespace gf {

struct GateP2Params {
  int median = 5;
  double min_area_ratio = 0.06;
  int morph_kernel = 5, morph_iterations = 1, margin = 5;
  bool contour = false;
  static const ParamSchema<GateP2Params>& schema();  ///< the node's params: these members, declared once
};

/// The whole step on one mask (also the straight-line reference's call).
/// `hand` gets every pixel written (a buffer of the right size is kept); `s`: buffers kept between frames.
void region_gate_p2(const cv::Mat& skin, const GateP2Params& p, cv::Mat& hand, HandRegions& regions, GateScratch* s = nullptr);

class RegionGateP2Node : public Node {
 public:
  static constexpr In<Mask> kMask{"MASK", "skin mask"};
  static constexpr Out<Mask> kHand{"MASK", "the hand region, cleaned"};
  static constexpr Out<HandRegions> kRegions{"REGIONS", "rectangle (with margin), centroid, area; or the rejection"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  GateP2Params p_;
  GateScratch scratch_;
  ImagePool hands_;
};

}  // namespace gf
