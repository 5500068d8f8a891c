# Pipeline P2 on synthetic scenes of the five gestures, to a results file only: no overlay video, so OpenCV's
# video and codec modules are never loaded (the smallest run; `gestureflow bench --startup` times it).
#   gestureflow run pipelines/p2_results.yaml --stats
name: p2_results
include: [include/p2_core.yaml]

nodes:
  - id: camera
    type: SynthSource
    params: {count: 150, classes: ["1", "2", "3", "4", "5"], difficulty: easy, persons: 10}
    outputs: {FRAME: frames}

  - id: results
    type: ResultsWriter
    params: {path: out/p2_results/results.jsonl, pipeline: p2}
    inputs: {FRAME: frames, GESTURE: p2.gesture, MASK: p2.skin}
