# The main job: both papers side by side on one stream, each driving its own robot.
#   P1 (YCbCr-Otsu skin, region gating, Hu moments + fingertips; here the fingertip count read by a rule, so no
#       training is needed) -> CommandPolicy with P1's rules -> NaoBullet, the NAO humanoid simulated in Bullet
#   P2 (RGB and HSV skin rules, morphology, pixel transitions), as published -> CommandPolicy -> TurtlebotBullet
# The built-in source is one synthetic person showing both papers' gestures as the papers define them (1 = index
# finger, 2 = index + middle, 3 = index to ring, 4 = four fingers, 5 = open hand, 0 = fist) under their stated
# conditions (plain wall, long sleeves, frontal hand): SynthSource's `conditions: paper`.
#
#   gesture  seconds  P1 -> NAO                          P2 -> TurtleBot
#   1        10       walk_forward (16 steps, P1's cap)  forward
#   3        7        turn_right (90 deg)                turn_left
#   2        7        turn_left (90 deg)                 backward
#   4        11       turn_back (180 deg)                turn_right
#   0        4        sit_down                           (not a P2 gesture: P2 as published reads the fist's
#                                                       knuckles as 2 or 3, so it backs or turns: a known limit)
#   5        4        stand_up                           stop
#
#   gestureflow run pipelines/side_by_side.yaml                        the scripted sequence above
#   gestureflow run pipelines/side_by_side.yaml --source camera:0      live: both robots follow your hand
#   gestureflow run pipelines/side_by_side.yaml --source FILE          a recording (video, image folder, dataset)
# Writes out/side_by_side/: video.mp4 (both overlays with both robots beside them), nao_footprints.png,
# turtlebot_trajectory.png, p1_results.jsonl, p2_results.jsonl; the log lists every command each robot executed.
name: side_by_side
include: [include/p2_core.yaml, include/p1_tips_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "1:10,3:7,2:7,4:11,0:4,5:4", difficulty: easy, conditions: paper, seed: 5}
    outputs: {FRAME: frames}

  # P1 -> NAO
  - id: p1_policy
    type: CommandPolicy
    params:
      commands: {"1": forward, "2": turn_left, "3": turn_right, "4": turn_back, "0": sit_down, "5": stand_up}
      vote_n: 5
      vote_window: 7
      refractory: 3
      only_after: {sit_down: [stand_up]}
      max_steps: 16
      step_period: 0.5
    inputs: {GESTURE: p1t.gesture}
    outputs: {COMMAND: p1_command}

  - id: nao
    type: NaoBullet
    params: {max_steps: 16, footprints: out/side_by_side/nao_footprints.png, view: true}
    inputs: {COMMAND: p1_command}
    outputs: {STATE: nao_state, VIEW: nao_view}

  # P2 -> TurtleBot
  - id: p2_policy
    type: CommandPolicy
    params:
      commands: {"1": forward, "2": backward, "3": turn_left, "4": turn_right, "5": stop}
      vote_n: 4
      vote_window: 6
      watchdog: 1.5
    inputs: {GESTURE: p2.gesture}
    outputs: {COMMAND: p2_command}

  - id: turtlebot
    type: TurtlebotBullet
    params: {linear_speed: 0.08, angular_speed: 0.23, trajectory: out/side_by_side/turtlebot_trajectory.png, view: true}
    inputs: {COMMAND: p2_command}
    outputs: {STATE: turtlebot_state, VIEW: turtlebot_view}

  # One video: P1's overlay with the NAO beside it above P2's overlay with the TurtleBot beside it.
  - id: p1_image
    type: OverlayImage
    params: {title: "P1: YCbCr-Otsu skin, Hu moments + fingertips -> NAO"}
    inputs: {FRAME: frames, MASK: p1.hand, REGIONS: p1.regions, FEATURES: p1.features, GESTURE: p1t.gesture,
             COMMAND: p1_command, SIDE: nao_view}
    outputs: {FRAME: p1_image}

  - id: p2_image
    type: OverlayImage
    params: {title: "P2: RGB+HSV skin rules, pixel transitions -> TurtleBot"}
    inputs: {FRAME: frames, MASK: p2.hand, REGIONS: p2.regions, FEATURES: p2.features, GESTURE: p2.gesture,
             COMMAND: p2_command, SIDE: turtlebot_view}
    outputs: {FRAME: p2_image}

  - id: mosaic
    type: Mosaic
    params: {columns: 1, width: 960}
    inputs: {A: p1_image, B: p2_image}
    outputs: {FRAME: both}

  - id: video
    type: OverlayWriter
    params: {path: out/side_by_side/video.mp4, annotate: false}
    inputs: {FRAME: both}

  - id: p1_results
    type: ResultsWriter
    params: {path: out/side_by_side/p1_results.jsonl, pipeline: p1}
    inputs: {FRAME: frames, GESTURE: p1t.gesture, COMMAND: p1_command, MASK: p1.skin}

  - id: p2_results
    type: ResultsWriter
    params: {path: out/side_by_side/p2_results.jsonl, pipeline: p2}
    inputs: {FRAME: frames, GESTURE: p2.gesture, COMMAND: p2_command, MASK: p2.skin}
