# Pipeline P2 on the sign-language digits, classes 1..5 (the paper's five gestures), from the repository root
# with ../shared beside it (or --set data.path=/your/copy/Dataset).
#   gestureflow run pipelines/p2_rules_digits.yaml
name: p2_rules_digits
include: [include/p2_core.yaml]

nodes:
  - id: data
    type: ImageFolderSource
    params: {path: ../shared/data/sign-language-digits/Dataset, classes: ["1", "2", "3", "4", "5"]}
    outputs: {FRAME: frames}

  - id: results
    type: ResultsWriter
    params: {path: out/p2_digits/results.jsonl, pipeline: p2}
    inputs: {FRAME: frames, GESTURE: p2.gesture}
