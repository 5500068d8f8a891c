# RosbagSource: built only when the ROS 1 Debian packages are present (tools/install_deps.sh --with-ros).
# rosbag_storage.pc asks for a pluginlib .pc that Debian lacks, so the include dirs and libraries are named here.
find_path(GF_ROSBAG_INCLUDE rosbag/bag.h)
find_path(GF_SENSOR_MSGS_INCLUDE sensor_msgs/Image.h)
set(GF_ROS_LIBS rosbag rosbag_storage roslz4 roscpp_serialization rostime cpp_common console_bridge class_loader
    rcutils rcpputils ament_index_cpp boost_filesystem)
set(GF_ROS_FOUND ON)
foreach(lib ${GF_ROS_LIBS})
  find_library(GF_ROS_LIB_${lib} ${lib})
  if(NOT GF_ROS_LIB_${lib})
    set(GF_ROS_FOUND OFF)
  endif()
endforeach()
if(NOT GF_ROSBAG_INCLUDE OR NOT GF_SENSOR_MSGS_INCLUDE)
  set(GF_ROS_FOUND OFF)
endif()
set(GF_ROS_FOUND ${GF_ROS_FOUND} PARENT_SCOPE)
if(NOT GF_ROS_FOUND)
  message(STATUS "ROS 1 (librosbag-dev, libsensor-msgs-dev) not found: RosbagSource is not built")
  return()
endif()
message(STATUS "ROS 1 found: building RosbagSource")

add_library(gf_ros_deps INTERFACE)
target_include_directories(gf_ros_deps SYSTEM INTERFACE ${GF_ROSBAG_INCLUDE} /usr/include/pluginlib
  /usr/include/class_loader /usr/include/rcpputils /usr/include/rcutils /usr/include/ament_index_cpp)
foreach(lib ${GF_ROS_LIBS})
  target_link_libraries(gf_ros_deps INTERFACE ${GF_ROS_LIB_${lib}})
endforeach()

gf_add_plugin(gf_rosbag plugin.cpp rosbag_source_node.cpp)
target_link_libraries(gf_rosbag PRIVATE gf_ros_deps)
# ROS 1 message headers use std::allocator<void>::rebind, which C++20 removed: this plugin is C++17
# (same compiler and standard library, so its build id matches core's).
set_target_properties(gf_rosbag PROPERTIES CXX_STANDARD 17)
