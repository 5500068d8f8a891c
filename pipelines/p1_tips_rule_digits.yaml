# P1's segmentation and fingertip features with a rule classifier, on the sign-language digits 0..5, from the
# repository root with ../shared beside it (or --set data.path=/your/copy/Dataset).
#   gestureflow run pipelines/p1_tips_rule_digits.yaml
name: p1_tips_rule_digits
include: [include/p1_tips_core.yaml]

nodes:
  - id: data
    type: ImageFolderSource
    params: {path: ../shared/data/sign-language-digits/Dataset, classes: ["0", "1", "2", "3", "4", "5"]}
    outputs: {FRAME: frames}

  - id: results
    type: ResultsWriter
    params: {path: out/p1_tips_digits/results.jsonl, pipeline: p1_tips_rule}
    inputs: {FRAME: frames, GESTURE: p1t.gesture}
