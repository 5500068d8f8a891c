// The ROS 1 bridge plugin: Twist commands to a real robot.
#include "gf/plugin.hpp"
#include "ros_twist_publisher_node.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::RosTwistPublisherNode>(); }

GF_PLUGIN("ros", GF_CORE_VERSION, register_nodes)
