# The robust pipeline (docs/robust.md): faces found and left out, skin adapted to the person, the hand cut at the
# wrist and chosen by a hand score, shape features of the normalised hand, an SVM with calibrated probabilities that
# rejects when unsure. On the sign-language digits 0..5 (../shared beside the repository, or --set data.path=DIR),
# evaluated on held-out persons, like p1_svm.yaml:
#   1. train (writes the model, then scores the test persons):
#        gestureflow train pipelines/robust.yaml --split person
#   2. run on the test persons, results in out/robust/results.jsonl:
#        gestureflow run pipelines/robust.yaml
#   3. side by side with the papers:
#        gestureflow compare --dataset ../shared/data/sign-language-digits/Dataset --classes 0,1,2,3,4,5 \
#          --train-split person pipelines/robust.yaml pipelines/p1_svm.yaml pipelines/p2_rules_digits.yaml
name: robust
include:
  - file: include/robust_core.yaml
    params: {rb_hand: {track: false}}   # unrelated images: no tracking from one to the next

nodes:
  - id: data
    type: ImageFolderSource
    params:
      path: ../shared/data/sign-language-digits/Dataset
      classes: ["0", "1", "2", "3", "4", "5"]
      split: test
      split_by: group
      group_regex: 'IMG_(\d+)'
      group_size: 10
      group_origin: 1118
    outputs: {FRAME: frames}

  - id: rb_svm
    type: SvmClassifier
    params: {model: out/models/robust.model, min_score: 0.3}
    inputs: {FEATURES: rb.features}
    outputs: {GESTURE: rb.gesture}

  - id: results
    type: ResultsWriter
    params: {path: out/robust/results.jsonl, pipeline: robust}
    inputs: {FRAME: frames, GESTURE: rb.gesture, MASK: rb.skin}
