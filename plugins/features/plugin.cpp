// The features plugin: from the hand region to a named feature vector.
#include "contour_hu_fingertips_node.hpp"
#include "gf/plugin.hpp"
#include "pixel_transition_count_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::ContourHuFingertipsNode>();
  r.add<gf::PixelTransitionCountNode>();
}

GF_PLUGIN("features", GF_CORE_VERSION, register_nodes)
