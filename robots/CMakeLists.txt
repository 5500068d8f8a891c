# Robot backends as plugins: turtlebot (TurtlebotBullet); ros (RosTwistPublisher, where ROS 1 is installed).
add_subdirectory(turtlebot)
add_subdirectory(ros)
set(GF_ROSCPP_FOUND ${GF_ROSCPP_FOUND} PARENT_SCOPE)
