# Interchangeability, the other way: P2's skin rule (SkinRgbHsv: R > G > B and H in (2, 28) degrees, S in
# (50, 200)) in front of P1's gating, features and SVM. Only the skin node differs from pipelines/p1_svm.yaml.
# On the sign-language digits 1..5 (P2's five gestures), evaluated on held-out persons:
#   gestureflow train pipelines/mix_rgbhsv_svm.yaml      (writes out/models/mix_rgbhsv_svm.model)
#   gestureflow run pipelines/mix_rgbhsv_svm.yaml
name: mix_rgbhsv_svm

nodes:
  - id: data
    type: ImageFolderSource
    params:
      path: ../shared/data/sign-language-digits/Dataset
      classes: ["1", "2", "3", "4", "5"]
      split: test
      split_by: group
      group_regex: 'IMG_(\d+)'
      group_size: 10
      group_origin: 1118
    outputs: {FRAME: frames}

  - id: skin
    type: SkinRgbHsv
    params: {h_min: 2, h_max: 28, s_min: 50, s_max: 200}
    inputs: {FRAME: frames}
    outputs: {MASK: skin}

  - id: gate
    type: RegionGateP1
    params: {min_area_ratio: 0.02, aspect_min: 0.7, aspect_max: 3.0, border: keep}
    inputs: {MASK: skin}
    outputs: {MASK: hand, REGIONS: regions}

  - id: features
    type: ContourHuFingertips
    inputs: {REGIONS: regions}
    outputs: {FEATURES: features}

  - id: svm
    type: SvmClassifier
    params: {model: out/models/mix_rgbhsv_svm.model}
    inputs: {FEATURES: features}
    outputs: {GESTURE: gesture}

  - id: results
    type: ResultsWriter
    params: {path: out/mix_rgbhsv_svm/results.jsonl, pipeline: mix_rgbhsv_svm}
    inputs: {FRAME: frames, GESTURE: gesture, MASK: skin}
