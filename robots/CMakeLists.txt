# Robot backends (nao_bullet, turtlebot_bullet, ros_bridge) are added here as plugins.
