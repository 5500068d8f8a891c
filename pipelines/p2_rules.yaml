# Pipeline P2 on synthetic scenes of the five gestures (1..5 fingers), with an overlay video and a results file.
#   gestureflow run pipelines/p2_rules.yaml --stats
# On your own dataset: pipelines/p2_rules_digits.yaml shows the source to use instead.
name: p2_rules
include: [include/p2_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {count: 150, classes: ["1", "2", "3", "4", "5"], difficulty: easy, persons: 10}
    outputs: {FRAME: frames}

  - id: results
    type: ResultsWriter
    params: {path: out/p2_rules/results.jsonl, pipeline: p2}
    inputs: {FRAME: frames, GESTURE: p2.gesture, MASK: p2.skin}

  - id: overlay
    type: OverlayWriter
    params: {path: out/p2_rules/overlay.avi}
    inputs: {FRAME: frames, MASK: p2.hand, REGIONS: p2.regions, FEATURES: p2.features, GESTURE: p2.gesture}
