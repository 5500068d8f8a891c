// The basic plugin: generic nodes used by the demo, the graph tests and the runtime benchmark.
#include "blend_node.hpp"
#include "frame_counter_node.hpp"
#include "gf/plugin.hpp"
#include "identity_node.hpp"
#include "synthetic_source_node.hpp"
#include "threshold_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::SyntheticSourceNode>();
  r.add<gf::IdentityNode>();
  r.add<gf::BlendNode>();
  r.add<gf::ThresholdNode>();
  r.add<gf::FrameCounterNode>();
}

GF_PLUGIN("basic", GF_CORE_VERSION, register_nodes)
