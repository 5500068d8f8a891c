#include "finger_count_rule_node.hpp"

#include <algorithm>
#include <cmath>

namespace gf {

NodeSpec FingerCountRuleNode::spec() {
  NodeSpec s;
  s.type = "FingerCountRule";
  s.summary = "P2 classifier: finger count -> gesture label (same outputs as the SVM)";
  s.doc = "Reads the count from the named feature. Rejects with the features' reason, count_out_of_range, or "
          "no_label. labels maps counts to names; empty means the count itself.";
  s.input("FEATURES", PortType::Features, "features with a finger count");
  s.output("GESTURE", PortType::Gesture, "label with score 1, or a rejection");
  s.param(param_string("feature", "fingers", "name of the count feature"));
  s.param(param_int("min_count", 1, "smallest count that is a gesture").range(0, 100));
  s.param(param_int("max_count", 5, "largest count that is a gesture").range(0, 100));
  s.param(param_map("labels", "count -> label (empty: the count itself)"));
  s.example = "- id: rule\n  type: FingerCountRule\n  inputs: {FEATURES: features}\n  outputs: {GESTURE: gesture}";
  return s;
}

Status FingerCountRuleNode::open(const Params& p) {
  feature_ = p.get<std::string>("feature");
  min_ = p.get<int>("min_count");
  max_ = p.get<int>("max_count");
  if (min_ > max_) return Status::error("min_count must not exceed max_count");
  const YAML::Node& m = p.raw("labels");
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
  const Features& f = ctx.in<Features>("FEATURES");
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
  ctx.emit("GESTURE", std::move(g));
  return Status::ok();
}

}  // namespace gf
