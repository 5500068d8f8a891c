# P1's segmentation and features (include/p1_core.yaml) with the fingertip count read by the rule classifier
# instead of an SVM: six gestures, 0..5 fingers. Needs no training. Reads `frames`, produces `p1t.gesture`.
include: [p1_core.yaml]
nodes:
  - id: p1t_rule
    type: FingerCountRule
    params: {feature: fingertips, min_count: 0, max_count: 5}
    inputs: {FEATURES: p1.features}
    outputs: {GESTURE: p1t.gesture}
