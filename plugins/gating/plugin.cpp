// The gating plugin: from a skin mask to the hand region (or a rejection with its reason).
#include "gf/plugin.hpp"
#include "region_gate_p1_node.hpp"
#include "region_gate_p2_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::RegionGateP1Node>();
  r.add<gf::RegionGateP2Node>();
}

GF_PLUGIN("gating", GF_CORE_VERSION, register_nodes)
