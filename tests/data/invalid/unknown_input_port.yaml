nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: mask
    type: Threshold
    inputs: {FRAMES: frames}
