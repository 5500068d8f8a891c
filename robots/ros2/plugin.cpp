// The ROS 2 bridge plugin (over Cyclone DDS, no ROS install): Twist commands to a ROS 2 robot.
#include "gf/plugin.hpp"
#include "ros2_twist_publisher_node.hpp"

static void register_nodes(gf::Registrar& r) { r.add<gf::Ros2TwistPublisherNode>(); }

GF_PLUGIN("ros2", GF_CORE_VERSION, register_nodes)
