nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: pass
    type: Identity
    inputs: {IN: framez}
