# Pipeline P2 driving a real TurtleBot over ROS 1: a camera -> P2's recognition -> CommandPolicy ->
# RosTwistPublisher (geometry_msgs/Twist on /cmd_vel at 10 Hz while moving; zero on stop, on the watchdog, and
# when gestureflow exits, Ctrl-C included). Start roscore (or point ROS_MASTER_URI at the robot's master) first:
#   gestureflow run pipelines/p2_ros.yaml
#   gestureflow run pipelines/p2_ros.yaml --set ros.topic=/mobile_base/commands/velocity   (a bare Kobuki)
#   gestureflow run pipelines/p2_ros.yaml --source synth-sequence                       (no camera: a synthetic person)
# Gestures: 1 forward, 2 backward, 3 turn left, 4 turn right, 5 stop.
name: p2_ros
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

  - id: ros
    type: RosTwistPublisher
    params: {topic: /cmd_vel, rate: 10, linear_speed: 0.2, angular_speed: 1.0}
    inputs: {COMMAND: command}
