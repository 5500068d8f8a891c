# The demo: a built-in synthetic recording (rendered on the fly, nothing stored) of one person showing a timed
# gesture sequence, written out as an annotated overlay video and a results file.
#   gestureflow run pipelines/demo.yaml --stats
# Until the recognition pipelines land, the overlay shows the ground truth (mask outline and label) that every
# frame carries; pipelines/p1_*.yaml and p2_*.yaml add the recognized gesture.
name: demo

nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "5:2,0:1.5,2:2,1:2,3:2,4:2", difficulty: easy, seed: 7}
    outputs: {FRAME: frames}

  - id: overlay
    type: OverlayWriter
    params: {path: out/demo/overlay.avi}
    inputs: {FRAME: frames}

  - id: results
    type: ResultsWriter
    params: {path: out/demo/results.jsonl, pipeline: demo}
    inputs: {FRAME: frames}
