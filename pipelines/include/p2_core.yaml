# Pipeline P2 (RGB∧HSV skin rule, morphological gating, pixel-transition finger count), without a source:
# reads the stream `frames`, produces `p2.gesture` (and p2.skin, p2.hand, p2.regions, p2.features on the way).
# Included by p2_rules.yaml, p2_rules_digits.yaml and the side-by-side pipelines.
nodes:
  - id: p2_skin
    type: SkinRgbHsv
    params: {h_min: 2, h_max: 28, s_min: 50, s_max: 200}
    inputs: {FRAME: frames}
    outputs: {MASK: p2.skin}

  - id: p2_gate
    type: RegionGateP2
    params: {median: 5, min_area_ratio: 0.06, morph_kernel: 5, morph_iterations: 1, margin: 5}
    inputs: {MASK: p2.skin}
    outputs: {MASK: p2.hand, REGIONS: p2.regions}

  - id: p2_count
    type: PixelTransitionCount
    params: {band: 0.2916667, five_distance: 16}
    inputs: {MASK: p2.hand, REGIONS: p2.regions}
    outputs: {FEATURES: p2.features}

  - id: p2_rule
    type: FingerCountRule
    params: {min_count: 1, max_count: 5}
    inputs: {FEATURES: p2.features}
    outputs: {GESTURE: p2.gesture}
