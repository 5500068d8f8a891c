// The sinks plugin: results file, overlay video, live window.
#include "gf/plugin.hpp"
#include "overlay_window_node.hpp"
#include "overlay_writer_node.hpp"
#include "results_writer_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::ResultsWriterNode>();
  r.add<gf::OverlayWriterNode>();
  r.add<gf::OverlayWindowNode>();
}

GF_PLUGIN("sinks", GF_CORE_VERSION, register_nodes)
