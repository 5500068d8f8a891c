# Pipeline P2 driving a TurtleBot: P2's recognition (include/p2_core.yaml) -> CommandPolicy -> TurtlebotBullet,
# the Kobuki base simulated in Bullet. Gestures: 1 forward, 2 backward, 3 turn left, 4 turn right, 5 stop.
# The built-in source is a synthetic person showing a scripted gesture sequence (rendered on the fly) as the paper
# defines its gestures, under its conditions (conditions: paper; the robot drives the script exactly, 100% of frames):
#   gestureflow run pipelines/p2_turtlebot.yaml                       (= --source synth-sequence)
#   gestureflow run pipelines/p2_turtlebot.yaml --source camera       (a live camera: the robot follows you)
# Writes out/p2_turtlebot/overlay.avi, trajectory.png (top-down: ground truth and odometry) and results.jsonl.
name: p2_turtlebot
include: [include/p2_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "1:4,3:2,1:3,4:2,2:2,5:2", difficulty: easy, conditions: paper, seed: 5}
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

  - id: robot
    type: TurtlebotBullet
    params: {linear_speed: 0.2, angular_speed: 1.0, trajectory: out/p2_turtlebot/trajectory.png}
    inputs: {COMMAND: command}
    outputs: {STATE: robot_state}

  - id: overlay
    type: OverlayWriter
    params: {path: out/p2_turtlebot/overlay.avi}
    inputs: {FRAME: frames, MASK: p2.hand, REGIONS: p2.regions, FEATURES: p2.features, GESTURE: p2.gesture}

  - id: results
    type: ResultsWriter
    params: {path: out/p2_turtlebot/results.jsonl, pipeline: p2_turtlebot}
    inputs: {FRAME: frames, GESTURE: p2.gesture, COMMAND: command}
