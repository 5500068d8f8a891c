# P2 with its skin step swapped for P1's (SkinYCbCrOtsu); everything else is include/p2_core.yaml. On the digits 1..5.
#   gestureflow run pipelines/mix_ycbcr_transitions.yaml
name: mix_ycbcr_transitions
include:
  - file: include/p2_core.yaml
    replace: {p2_skin: {type: SkinYCbCrOtsu}}
nodes:
  - id: data
    type: ImageFolderSource
    params: {path: ../shared/data/sign-language-digits/Dataset, classes: ["1", "2", "3", "4", "5"]}
    outputs: {FRAME: frames}
  - id: results
    type: ResultsWriter
    params: {path: out/mix_ycbcr_transitions/results.jsonl, pipeline: mix_ycbcr_transitions}
    inputs: {FRAME: frames, GESTURE: p2.gesture}
