# Pipeline P1's segmentation and features with the fingertip-count rule (include/p1_tips_core.yaml, needs no
# training) on synthetic scenes of 0..5 fingers, to a results file only: no overlay video, so OpenCV's video and
# codec modules are never loaded (`gestureflow bench --startup` times it).
#   gestureflow run pipelines/p1_results.yaml --stats
name: p1_results
include: [include/p1_tips_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {count: 180, classes: ["0", "1", "2", "3", "4", "5"], difficulty: easy, persons: 10}
    outputs: {FRAME: frames}

  - id: results
    type: ResultsWriter
    params: {path: out/p1_results/results.jsonl, pipeline: p1_tips}
    inputs: {FRAME: frames, GESTURE: p1t.gesture, MASK: p1.skin}
