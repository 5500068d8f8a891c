# Robot backends as plugins: turtlebot (TurtlebotBullet); nao (NaoBullet); ros (RosTwistPublisher, where ROS 1 is
# installed); ros2 (Ros2TwistPublisher over Cyclone DDS, where it is installed). common: what the bridges share.
add_subdirectory(scene)
add_subdirectory(turtlebot)
add_subdirectory(nao)
add_subdirectory(ros)
add_subdirectory(ros2)
set(GF_ROSCPP_FOUND ${GF_ROSCPP_FOUND} PARENT_SCOPE)
set(GF_CYCLONEDDS_FOUND ${GF_CYCLONEDDS_FOUND} PARENT_SCOPE)
