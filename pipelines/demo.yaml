# The demo: a built-in synthetic recording (rendered on the fly, nothing stored) of one person showing a timed
# gesture sequence, seen by two pipelines at once from one stream:
#   - p2:  pipeline P2 as published (pipelines/include/p2_core.yaml)
#   - p1t: P1's segmentation and fingertip features with a rule classifier (pipelines/include/p1_tips_core.yaml)
# Each writes an annotated overlay video and a results file under out/demo/.
#   gestureflow run pipelines/demo.yaml --stats
# The overlays show the hand mask (green), rectangle/contour (blue/yellow), the fingers or fingertips counted
# (red), the recognized gesture, and the ground truth (magenta outline and label) every synthetic frame carries.
name: demo
include: [include/p2_core.yaml, include/p1_tips_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "5:2,1:2,2:2,3:2,4:2,0:2", difficulty: easy, seed: 7}
    outputs: {FRAME: frames}

  - id: p2_overlay
    type: OverlayWriter
    params: {path: out/demo/p2_overlay.avi}
    inputs: {FRAME: frames, MASK: p2.hand, REGIONS: p2.regions, FEATURES: p2.features, GESTURE: p2.gesture}

  - id: p2_results
    type: ResultsWriter
    params: {path: out/demo/p2_results.jsonl, pipeline: p2}
    inputs: {FRAME: frames, GESTURE: p2.gesture, MASK: p2.skin}

  - id: p1t_overlay
    type: OverlayWriter
    params: {path: out/demo/p1t_overlay.avi}
    inputs: {FRAME: frames, MASK: p1.hand, REGIONS: p1.regions, FEATURES: p1.features, GESTURE: p1t.gesture}

  - id: p1t_results
    type: ResultsWriter
    params: {path: out/demo/p1t_results.jsonl, pipeline: p1t}
    inputs: {FRAME: frames, GESTURE: p1t.gesture, MASK: p1.skin}
