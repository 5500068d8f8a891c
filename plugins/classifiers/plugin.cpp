// The classifiers plugin: features to gestures (label, score, rejection).
#include "finger_count_rule_node.hpp"
#include "gf/plugin.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::FingerCountRuleNode>(); }

GF_PLUGIN("classifiers", GF_CORE_VERSION, register_nodes)
