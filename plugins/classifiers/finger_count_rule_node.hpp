#pragma once
// FingerCountRule — pipeline P2's classifier: a finger count (a named feature) to a gesture label, with the same
// outputs as the learned classifiers (label, score, rejected flag and reason), so P2's features can feed an SVM and
// P1's segmentation can feed this rule. Accepted gestures score 1. Rejected: the features' own reason (no_skin,
// too_small, five_off_centre, …), or `count_out_of_range` for a count outside [min_count, max_count] (P2 knows
// five gestures, 1..5, so a fist is rejected), or `no_label` for a count the label map lacks.
//
// Inputs:  FEATURES (Features)
// Outputs: GESTURE (Gesture)
// Params:  feature string = "fingers", min_count int = 1, max_count int = 5,
//          labels map = {} (count -> label; empty: the count itself, "1".."5")
//
//   - id: rule
//     type: FingerCountRule
//     params: {labels: {1: forward, 2: backward, 3: turn_left, 4: turn_right, 5: stop}}
//     inputs: {FEATURES: features}
//     outputs: {GESTURE: gesture}
#include <map>

#include "gf/param_schema.hpp"

namespace gf {

struct FingerCountRuleParams {
  std::string feature = "fingers";
  int min_count = 1, max_count = 5;
  YAML::Node labels;
  static const ParamSchema<FingerCountRuleParams>& schema();
};

class FingerCountRuleNode : public Node {
 public:
  static constexpr In<Features> kFeatures{"FEATURES", "features with a finger count"};
  static constexpr Out<Gesture> kGesture{"GESTURE", "label with score 1, or a rejection"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  std::string feature_;
  int min_ = 1, max_ = 5;
  std::map<int, std::string> labels_;
};

}  // namespace gf
