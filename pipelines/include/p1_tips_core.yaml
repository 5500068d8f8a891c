# P1's segmentation and features (SkinYCbCrOtsu, RegionGateP1, ContourHuFingertips) with the fingertip count read
# by the rule classifier instead of an SVM: six gestures, 0..5 fingers. Reads `frames`, produces `p1t.gesture`.
# `border: keep`, since in real photos the wrist enters from the image edge (the paper's `ignore` rejects 97% of
# the sign-language digits).
nodes:
  - id: p1t_skin
    type: SkinYCbCrOtsu
    inputs: {FRAME: frames}
    outputs: {MASK: p1t.skin}

  - id: p1t_gate
    type: RegionGateP1
    params: {min_area_ratio: 0.02, aspect_min: 0.7, aspect_max: 3.0, border: keep}
    inputs: {MASK: p1t.skin}
    outputs: {MASK: p1t.hand, REGIONS: p1t.regions}

  - id: p1t_features
    type: ContourHuFingertips
    inputs: {REGIONS: p1t.regions}
    outputs: {FEATURES: p1t.features}

  - id: p1t_rule
    type: FingerCountRule
    params: {feature: fingertips, min_count: 0, max_count: 5}
    inputs: {FEATURES: p1t.features}
    outputs: {GESTURE: p1t.gesture}
