# RosTwistPublisher: built only when ROS 1's roscpp and geometry_msgs are installed (tools/install_deps.sh --with-ros).
find_package(ROS1 COMPONENTS roscpp)
set(GF_ROSCPP_FOUND ${ROS1_roscpp_FOUND} PARENT_SCOPE)
if(NOT ROS1_roscpp_FOUND)
  message(STATUS "roscpp/geometry_msgs not found: RosTwistPublisher is not built (tools/install_deps.sh --with-ros)")
  return()
endif()
message(STATUS "ROS 1 roscpp found: building RosTwistPublisher")
add_library(gf_roscpp_deps INTERFACE)  # the name the tests link
target_link_libraries(gf_roscpp_deps INTERFACE ROS1::roscpp)

gf_add_plugin(gf_ros COMPONENT ros plugin.cpp ros_twist_publisher_node.cpp)
target_link_libraries(gf_ros PRIVATE gf_roscpp_deps)
target_include_directories(gf_ros PRIVATE ${PROJECT_SOURCE_DIR}/robots/common)
set_target_properties(gf_ros PROPERTIES CXX_STANDARD 17)
