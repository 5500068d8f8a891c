// The skin plugin: skin segmenters (one interface: FRAME in, MASK out).
#include "gf/plugin.hpp"
#include "skin_rgb_hsv_node.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::SkinRgbHsvNode>(); }

GF_PLUGIN("skin", GF_CORE_VERSION, register_nodes)
