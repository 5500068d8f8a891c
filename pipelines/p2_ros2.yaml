# Pipeline P2 driving a ROS 2 robot (TurtleBot 3/4, ...) with no ROS install: a camera -> P2's recognition ->
# CommandPolicy -> Ros2TwistPublisher (geometry_msgs/msg/Twist on the ROS 2 topic cmd_vel, i.e. DDS topic rt/cmd_vel,
# through Cyclone DDS; 10 Hz while moving; zero on stop, on the watchdog, and when gestureflow exits, Ctrl-C
# included). The robot's ROS_DOMAIN_ID is read from the environment (or set ros2.domain):
#   gestureflow run pipelines/p2_ros2.yaml
#   ROS_DOMAIN_ID=30 gestureflow run pipelines/p2_ros2.yaml
#   gestureflow run pipelines/p2_ros2.yaml --source synth:1:3,3:2,5:2     (no camera: a synthetic person)
# Gestures: 1 forward, 2 backward, 3 turn left, 4 turn right, 5 stop.
name: p2_ros2
include: [include/p2_core.yaml]

nodes:
  - id: camera
    type: CameraSource
    params: {device: "0"}
    outputs: {FRAME: frames}

  - id: policy
    type: CommandPolicy
    params:
      commands: {"1": forward, "2": backward, "3": turn_left, "4": turn_right, "5": stop}
      vote_n: 4
      vote_window: 6
      watchdog: 1.5
    inputs: {GESTURE: p2.gesture}
    outputs: {COMMAND: command}

  - id: ros2
    type: Ros2TwistPublisher
    params: {topic: cmd_vel, rate: 10, linear_speed: 0.2, angular_speed: 1.0}
    inputs: {COMMAND: command}
