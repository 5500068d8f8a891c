nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: mix
    type: Blend
    inputs: {A: frames, B: loop}
    outputs: {OUT: mixed}
  - id: back
    type: Identity
    inputs: {IN: mixed}
    outputs: {OUT: loop}
