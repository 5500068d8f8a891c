// The classifiers plugin: features to gestures (label, score, rejection).
#include "finger_count_rule_node.hpp"
#include "gf/plugin.hpp"
#include "trained_classifier_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::FingerCountRuleNode>();
  r.add<gf::SvmClassifierNode>();
  r.add<gf::TemplateClassifierNode>();
}

GF_PLUGIN("classifiers", GF_CORE_VERSION, register_nodes)
