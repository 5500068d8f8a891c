# Interchangeability, one way: P1's skin step (SkinYCbCrOtsu) in front of P2's gating and finger count. Only the
# skin node differs from pipelines/include/p2_core.yaml. On the sign-language digits 1..5, from the repository
# root with ../shared beside it.
#   gestureflow run pipelines/mix_ycbcr_transitions.yaml
name: mix_ycbcr_transitions

nodes:
  - id: data
    type: ImageFolderSource
    params: {path: ../shared/data/sign-language-digits/Dataset, classes: ["1", "2", "3", "4", "5"]}
    outputs: {FRAME: frames}

  - id: skin
    type: SkinYCbCrOtsu
    inputs: {FRAME: frames}
    outputs: {MASK: skin}

  - id: gate
    type: RegionGateP2
    inputs: {MASK: skin}
    outputs: {MASK: hand, REGIONS: regions}

  - id: count
    type: PixelTransitionCount
    inputs: {MASK: hand, REGIONS: regions}
    outputs: {FEATURES: features}

  - id: rule
    type: FingerCountRule
    inputs: {FEATURES: features}
    outputs: {GESTURE: gesture}

  - id: results
    type: ResultsWriter
    params: {path: out/mix_ycbcr_transitions/results.jsonl, pipeline: mix_ycbcr_transitions}
    inputs: {FRAME: frames, GESTURE: gesture}
