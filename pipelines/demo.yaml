# The demo: a built-in synthetic recording (rendered on the fly, nothing stored) of one person showing a timed
# gesture sequence, recognized by pipeline P2 (pipelines/include/p2_core.yaml), written out as an annotated overlay
# video and a results file.
#   gestureflow run pipelines/demo.yaml --stats
# The overlay shows P2's hand mask (green), rectangle and centroid (blue), the finger centres it counted (red),
# the recognized gesture, and the ground truth (magenta outline and label) that every synthetic frame carries.
name: demo
include: [include/p2_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "5:2,1:2,2:2,3:2,4:2", difficulty: easy, seed: 7}
    outputs: {FRAME: frames}

  - id: overlay
    type: OverlayWriter
    params: {path: out/demo/overlay.avi}
    inputs: {FRAME: frames, MASK: p2.hand, REGIONS: p2.regions, FEATURES: p2.features, GESTURE: p2.gesture}

  - id: results
    type: ResultsWriter
    params: {path: out/demo/results.jsonl, pipeline: p2}
    inputs: {FRAME: frames, GESTURE: p2.gesture, MASK: p2.skin}
