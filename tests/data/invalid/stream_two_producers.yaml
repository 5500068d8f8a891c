nodes:
  - id: cam1
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: cam2
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: pass
    type: Identity
    inputs: {IN: frames}
