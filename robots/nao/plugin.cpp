// The NAO plugin: a simulated NAO V5 humanoid in Bullet (P1's robot).
#include "gf/plugin.hpp"
#include "nao_bullet_node.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::NaoBulletNode>(); }

GF_PLUGIN("nao", GF_CORE_VERSION, register_nodes)
