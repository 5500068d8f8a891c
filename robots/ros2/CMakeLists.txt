# Ros2TwistPublisher: ROS 2 without ROS, over Eclipse Cyclone DDS (Debian: cyclonedds-dev, cyclonedds-tools for
# idlc). Built only where Cyclone DDS is installed (tools/install_deps.sh installs it).
find_package(CycloneDDS QUIET GLOBAL)  # GLOBAL: tests/ links CycloneDDS::ddsc too
set(GF_CYCLONEDDS_FOUND ${CycloneDDS_FOUND} PARENT_SCOPE)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: Ros2TwistPublisher is not built (apt-get install cyclonedds-dev cyclonedds-tools)")
  return()
endif()
message(STATUS "Cyclone DDS ${CycloneDDS_VERSION} found: building Ros2TwistPublisher")
# idlc generates C (the type descriptor): the project enables C for it.
idlc_generate(TARGET gf_ros2_twist_idl FILES Twist.idl DEFAULT_EXTENSIBILITY final)
set_target_properties(gf_ros2_twist_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

gf_add_plugin(gf_ros2 COMPONENT ros plugin.cpp ros2_twist_publisher_node.cpp)
target_link_libraries(gf_ros2 PRIVATE gf_ros2_twist_idl CycloneDDS::ddsc)
target_include_directories(gf_ros2 PRIVATE ${PROJECT_SOURCE_DIR}/robots/common)
