# Robot backends as plugins: turtlebot (TurtlebotBullet); ros (RosTwistPublisher, where ROS 1 is installed).
add_subdirectory(turtlebot)
