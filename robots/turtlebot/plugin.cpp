// The TurtleBot plugin: a simulated Kobuki diff-drive base in Bullet.
#include "gf/plugin.hpp"
#include "turtlebot_bullet_node.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::TurtlebotBulletNode>(); }

GF_PLUGIN("turtlebot", GF_CORE_VERSION, register_nodes)
