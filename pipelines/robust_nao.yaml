# The robust pipeline with P1's NAO rules: robust recognition (include/robust_core.yaml) -> SVM -> GestureSmoother ->
# CommandPolicy with P1's rules (six gestures: 1 walk forward, 2 turn left, 3 turn right, 4 turn back, 0 (a fist)
# sit down, 5 stand up; walks of at most 16 steps; 3 s refractory; after sit down only stand up). The NAO backend
# (NaoBullet, issue 13) is not built yet: the pipeline stops at the command, recorded per frame in results.jsonl.
# The built-in source is the same synthetic person as robust_turtlebot.yaml's (a sideways thumb, clutter), showing
# 1 2 3 0 2 5: walk, left, right, sit, then a blocked "2", then stand.
#   1. train as for robust_turtlebot.yaml (the same model, out/models/robust_synth.model)
#   2. gestureflow run pipelines/robust_nao.yaml
name: robust_nao
include: [include/robust_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "1:4,2:4,3:4,0:4,2:4,5:4", difficulty: medium, extras: [thumb], seed: 7}
    outputs: {FRAME: frames}

  - id: rb_svm
    type: SvmClassifier
    params: {model: out/models/robust_synth.model, min_score: 0.3}
    inputs: {FEATURES: rb.features}
    outputs: {GESTURE: rb.gesture}

  - id: smooth
    type: GestureSmoother
    params: {window: 9, enter: 6, keep: 3}
    inputs: {GESTURE: rb.gesture}
    outputs: {GESTURE: rb.stable}

  - id: policy
    type: CommandPolicy
    params:
      commands: {"1": forward, "2": turn_left, "3": turn_right, "4": turn_back, "0": sit_down, "5": stand_up}
      refractory: 3
      only_after: {sit_down: [stand_up]}
      max_steps: 16
      step_period: 0.5
    inputs: {GESTURE: rb.stable}
    outputs: {COMMAND: command}

  - id: overlay
    type: OverlayWriter
    params: {path: out/robust_nao/overlay.avi}
    inputs: {FRAME: frames, MASK: rb.hand, REGIONS: rb.regions, FEATURES: rb.features, GESTURE: rb.stable, COMMAND: command}

  - id: results
    type: ResultsWriter
    params: {path: out/robust_nao/results.jsonl, pipeline: robust_nao}
    inputs: {FRAME: frames, GESTURE: rb.stable, COMMAND: command, MASK: rb.skin}
