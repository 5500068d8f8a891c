#pragma once
// PixelTransitionCount — pipeline P2's finger count (TurtleBot paper, recognition step): along each row of the
// top `band` (7/24) of the hand rectangle, count the 0→1 transitions of the hand mask; a row that crosses k
// fingers has k of them (and k 1→0 ones: "transitions / 2" in the paper's terms, since the 5 px margin makes
// every row start and end outside the hand).
//
// Row aggregation: fingers = the largest count that at least `min_rows` (3) rows of the band reach. The band's
// top rows cross only the longest fingers and its bottom rows may cross the palm, so neither the mode (too low)
// nor the plain maximum (one noisy row) is right; "at least min_rows rows" keeps the maximum and drops
// single-row noise. Runs shorter than `min_run` pixels are not fingers.
//
// "Five" also needs the distance between the rectangle's centre and the hand's centroid below `five_distance`
// (16 px, as the paper); with `scale_distance: true` the threshold is `five_distance_ratio` of the rectangle's
// height instead (off by default, for fidelity). A five that fails it is rejected as `five_off_centre`.
//
// Inputs:  MASK (Mask: the hand region), REGIONS (HandRegions)
// Outputs: FEATURES (Features: fingers, transitions, centre_distance, band_rows; points = finger centres)
// Params:  band double (0, 1] = 0.2916667, min_run int [1, 100] = 2, min_rows int [1, 100] = 3,
//          five_distance double [0, 10000] = 16, scale_distance bool = false, five_distance_ratio double = 0.1
//
//   - id: count
//     type: PixelTransitionCount
//     inputs: {MASK: hand, REGIONS: regions}
//     outputs: {FEATURES: features}
#include "gf/param_schema.hpp"

namespace gf {

struct TransitionParams {
  double band = 7.0 / 24.0;
  int min_run = 2, min_rows = 3;
  double five_distance = 16, five_distance_ratio = 0.1;
  bool scale_distance = false;
  static const ParamSchema<TransitionParams>& schema();  ///< the node's params: these members, declared once
};

/// The count on one hand (also the straight-line reference's call).
Features pixel_transition_count(const cv::Mat& hand, const HandRegions& regions, const TransitionParams& p);

class PixelTransitionCountNode : public Node {
 public:
  static constexpr In<Mask> kMask{"MASK", "the hand region mask"};
  static constexpr In<HandRegions> kRegions{"REGIONS", "the hand rectangle and centroid"};
  static constexpr Out<Features> kFeatures{"FEATURES", "fingers, transitions, centre_distance, band_rows; finger centres"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  TransitionParams p_;
};

}  // namespace gf
