// The synth plugin: rendered gesture scenes with ground truth.
#include "gf/plugin.hpp"
#include "synth_source_node.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::SynthSourceNode>(); }

GF_PLUGIN("synth", GF_CORE_VERSION, register_nodes)
