// The policy plugin: gestures to robot-agnostic commands.
#include "command_policy_node.hpp"
#include "gf/plugin.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::CommandPolicyNode>(); }

GF_PLUGIN("policy", GF_CORE_VERSION, register_nodes)
