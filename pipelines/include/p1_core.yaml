# Pipeline P1's segmentation and features, shared by every P1 pipeline: SkinYCbCrOtsu (YCbCr Gaussian similarity,
# Otsu threshold) -> RegionGateP1 (area >= 2% of the image, height/width in [0.7, 3.0]) -> ContourHuFingertips
# (7 Hu moments of the contour, log-scaled, + the fingertip count). Reads `frames`, produces p1.skin, p1.hand,
# p1.regions and p1.features (hu1..hu7, fingertips).
# `border: keep`: in real photos the wrist enters from the image edge, and the paper's `ignore` rejects 97% of the
# sign-language digits; `--set p1_gate.border=ignore` runs the paper's rule.
nodes:
  - id: p1_skin
    type: SkinYCbCrOtsu
    inputs: {FRAME: frames}
    outputs: {MASK: p1.skin}

  - id: p1_gate
    type: RegionGateP1
    params: {min_area_ratio: 0.02, aspect_min: 0.7, aspect_max: 3.0, border: keep}
    inputs: {MASK: p1.skin}
    outputs: {MASK: p1.hand, REGIONS: p1.regions}

  - id: p1_features
    type: ContourHuFingertips
    inputs: {REGIONS: p1.regions}
    outputs: {FEATURES: p1.features}
