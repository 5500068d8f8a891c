# Pipeline P1 driving a NAO: P1's segmentation and fingertip count (include/p1_tips_core.yaml, no training needed)
# -> CommandPolicy with P1's rules -> NaoBullet, the NAO V5 humanoid simulated in Bullet (docs/nao.md).
# Gestures (P1): 1 walk forward (at most 16 steps), 2 turn left, 3 turn right, 4 turn back, 0 (a fist) sit down,
# 5 stand up; 3 s refractory after every accepted gesture; after "sit down" only "stand up" is accepted.
# The built-in source is a synthetic person under P1's stated conditions (plain background, sleeves, frontal hand)
# showing a scripted sequence that exercises every rule:
#   1 (walk) · 3 too early (refractory) · 1 held on (the walk ends after its 16 steps; the held 1 does not restart it)
#   · 2 (turn left) · 4 (turn back, cutting the left turn short at its next safe phase) · 0 (sit down, cutting the
#   turn back short) · 2 (blocked: sitting) · 5 (stand up)
#   gestureflow run pipelines/p1_nao.yaml
#   gestureflow run pipelines/p1_nao.yaml --source camera       (a live camera: the NAO follows you)
# Writes out/p1_nao/overlay.avi (what P1 saw, with the simulated NAO beside it at every frame), robot.avi (the NAO
# alone, 25 frames per simulated second, to the end of its last motion), footprints.png and results.jsonl;
# the log lists every accepted, suppressed and executed command.
name: p1_nao
include: [include/p1_tips_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "1:2,3:1,1:8,2:4,4:6,0:5,2:2,5:6", difficulty: easy, seed: 3}
    outputs: {FRAME: frames}

  - id: policy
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
    outputs: {COMMAND: command}

  - id: robot
    type: NaoBullet
    params: {max_steps: 16, footprints: out/p1_nao/footprints.png, robot_video: out/p1_nao/robot.avi, view: true}
    inputs: {COMMAND: command}
    outputs: {STATE: robot_state, VIEW: robot_view}

  - id: overlay
    type: OverlayWriter
    params: {path: out/p1_nao/overlay.avi}
    inputs: {FRAME: frames, MASK: p1.hand, REGIONS: p1.regions, FEATURES: p1.features, GESTURE: p1t.gesture, COMMAND: command,
             SIDE: robot_view}

  - id: results
    type: ResultsWriter
    params: {path: out/p1_nao/results.jsonl, pipeline: p1_nao}
    inputs: {FRAME: frames, GESTURE: p1t.gesture, COMMAND: command}
