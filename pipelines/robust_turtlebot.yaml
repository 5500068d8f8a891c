# The robust pipeline driving the simulated TurtleBot: robust recognition (include/robust_core.yaml) -> an SVM
# trained on synthetic scenes -> GestureSmoother (one clean change instead of flicker) -> CommandPolicy with P2's
# gestures (1 forward, 2 backward, 3 turn left, 4 turn right, 5 stop; 0 = a fist also stops) -> TurtlebotBullet.
# The built-in source is a synthetic person in a cluttered room showing the script, a raised thumb held sideways;
# the model is trained on such scenes with the person's own face beside the hand too:
#   1. train the SVM on rendered scenes (out/models/robust_synth.model):
#        gestureflow synth --out out/robust_synth --per-class 150 --persons 24 --difficulty medium --extras face,thumb --force
#        gestureflow train pipelines/robust_turtlebot.yaml --source dataset:out/robust_synth/manifest.csv --split person
#   2. gestureflow run pipelines/robust_turtlebot.yaml            (or --source camera:0 live)
# Writes out/robust_turtlebot/overlay.avi, trajectory.png and results.jsonl.
name: robust_turtlebot
include: [include/robust_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "1:4,3:2,1:3,4:2,2:2,5:2", difficulty: medium, extras: [thumb], seed: 7}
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
      commands: {"0": stop, "1": forward, "2": backward, "3": turn_left, "4": turn_right, "5": stop}
      vote_n: 4
      vote_window: 6
      watchdog: 1.5
    inputs: {GESTURE: rb.stable}
    outputs: {COMMAND: command}

  - id: robot
    type: TurtlebotBullet
    params: {linear_speed: 0.2, angular_speed: 1.0, trajectory: out/robust_turtlebot/trajectory.png}
    inputs: {COMMAND: command}
    outputs: {STATE: robot_state}

  - id: overlay
    type: OverlayWriter
    params: {path: out/robust_turtlebot/overlay.avi}
    inputs: {FRAME: frames, MASK: rb.hand, REGIONS: rb.regions, FEATURES: rb.features, GESTURE: rb.stable, COMMAND: command}

  - id: results
    type: ResultsWriter
    params: {path: out/robust_turtlebot/results.jsonl, pipeline: robust_turtlebot}
    inputs: {FRAME: frames, GESTURE: rb.stable, COMMAND: command, MASK: rb.skin}
