// The rosbag plugin: frames from ROS 1 bags.
#include "gf/plugin.hpp"
#include "rosbag_source_node.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::RosbagSourceNode>(); }

GF_PLUGIN("rosbag", GF_CORE_VERSION, register_nodes)
