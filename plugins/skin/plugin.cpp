// The skin plugin: skin segmenters (one interface: FRAME in, MASK out), interchangeable in a pipeline.
#include "gf/plugin.hpp"
#include "skin_rgb_hsv_node.hpp"
#include "skin_ycbcr_otsu_node.hpp"

static void register_nodes(gf::Registrar& r) {
  r.add<gf::SkinRgbHsvNode>();
  r.add<gf::SkinYCbCrOtsuNode>();
}

GF_PLUGIN("skin", GF_CORE_VERSION, register_nodes)
