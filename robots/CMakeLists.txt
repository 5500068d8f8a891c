# Robot backends as plugins: turtlebot (TurtlebotBullet); nao (NaoBullet); ros (RosTwistPublisher, where ROS 1 is installed).
add_subdirectory(scene)
add_subdirectory(turtlebot)
add_subdirectory(nao)
add_subdirectory(ros)
set(GF_ROSCPP_FOUND ${GF_ROSCPP_FOUND} PARENT_SCOPE)
