#include "finger_count_rule_node.hpp"

#include <algorithm>
#include <cmath>

namespace gf {

const ParamSchema<FingerCountRuleParams>& FingerCountRuleParams::schema() {
  static const auto s = ParamSchema<FingerCountRuleParams>::build([](auto& d) {
    using P = FingerCountRuleParams;
    d.field(&P::feature, "feature", "name of the count feature");
    d.field(&P::min_count, "min_count", "smallest count that is a gesture").range(0, 100);
    d.field(&P::max_count, "max_count", "largest count that is a gesture").range(0, 100);
    d.field(&P::labels, "labels", "count -> label (empty: the count itself)");
  });
  return s;
}

NodeSpec FingerCountRuleNode::spec() {
  NodeSpec s;
  s.type = "FingerCountRule";
  s.summary = "P2 classifier: finger count -> gesture label (same outputs as the SVM)";
  s.doc = "Reads the count from the named feature. Rejects with the features' reason, count_out_of_range, or "
          "no_label. labels maps counts to names; empty means the count itself.";
  s.input(kFeatures).output(kGesture).params_from(FingerCountRuleParams::schema());
  s.example = "- id: rule\n  type: FingerCountRule\n  inputs: {FEATURES: features}\n  outputs: {GESTURE: gesture}";
  return s;
}

Status FingerCountRuleNode::open(const Params& p) {
  const FingerCountRuleParams cfg = FingerCountRuleParams::schema().read(p);
  feature_ = cfg.feature;
  min_ = cfg.min_count;
  max_ = cfg.max_count;
  if (min_ > max_) return Status::error("min_count must not exceed max_count");
  const YAML::Node& m = cfg.labels;
  for (auto it = m.begin(); it != m.end(); ++it) {
    int k = 0;
    try {
      k = it->first.as<int>();
    } catch (...) {
      return Status::error("labels: key '" + it->first.Scalar() + "' is not a finger count");
    }
    if (!it->second.IsScalar()) return Status::error("labels: the label of " + std::to_string(k) + " must be a name");
    labels_[k] = it->second.Scalar();
  }
  return Status::ok();
}

Status FingerCountRuleNode::process(ProcessContext& ctx) {
  const Features& f = ctx.in(kFeatures);
  Gesture g;
  auto it = std::find(f.names.begin(), f.names.end(), feature_);
  if (!f.reject_reason.empty()) {
    g.rejected = true;
    g.reason = f.reject_reason;
  } else if (it == f.names.end()) {
    return Status::error("features have no '" + feature_ + "'");
  } else {
    const int count = static_cast<int>(std::lround(f.values[static_cast<std::size_t>(it - f.names.begin())]));
    if (count < min_ || count > max_) {
      g.rejected = true;
      g.reason = "count_out_of_range";
    } else if (!labels_.empty() && !labels_.count(count)) {
      g.rejected = true;
      g.reason = "no_label";
    } else {
      g.label = labels_.empty() ? std::to_string(count) : labels_[count];
      g.score = 1.0;
    }
  }
  ctx.emit(kGesture, std::move(g));
  return Status::ok();
}

}  // namespace gf
