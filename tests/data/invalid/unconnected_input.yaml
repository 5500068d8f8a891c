nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: mix
    type: Blend
    inputs: {A: frames}
