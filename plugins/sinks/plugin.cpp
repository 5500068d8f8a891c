// The sinks plugin: results file, overlay video, live window, overlay images and their mosaic.
#include "gf/plugin.hpp"
#include "overlay_image_node.hpp"
#include "overlay_window_node.hpp"
#include "overlay_writer_node.hpp"
#include "results_writer_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::ResultsWriterNode>();
  r.add<gf::OverlayWriterNode>();
  r.add<gf::OverlayWindowNode>();
  r.add<gf::OverlayImageNode>();
  r.add<gf::MosaicNode>();
}

GF_PLUGIN("sinks", GF_CORE_VERSION, register_nodes)
