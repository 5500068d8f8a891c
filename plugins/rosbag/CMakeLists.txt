# The ROS bag source: built only when the ROS 1 Debian packages are present (tools/install_deps.sh --with-ros).
find_package(ROS1 COMPONENTS rosbag)
set(GF_ROS_FOUND ${ROS1_rosbag_FOUND} PARENT_SCOPE)
if(NOT ROS1_rosbag_FOUND)
  message(STATUS "ROS 1 (librosbag-dev, libsensor-msgs-dev) not found: the ROS bag source is not built")
  return()
endif()
message(STATUS "ROS 1 found: building the ROS bag source")
add_library(gf_ros_deps INTERFACE)  # the name the tests link
target_link_libraries(gf_ros_deps INTERFACE ROS1::rosbag)

gf_add_plugin(gf_rosbag COMPONENT ros plugin.cpp rosbag_source_node.cpp)
target_link_libraries(gf_rosbag PRIVATE gf_ros_deps)
# ROS 1 message headers use std::allocator<void>::rebind, which C++20 removed: this plugin is C++17
# (same compiler and standard library, so its build id matches core's).
set_target_properties(gf_rosbag PROPERTIES CXX_STANDARD 17)
