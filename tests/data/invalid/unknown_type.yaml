nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: pass
    type: Identiy
    inputs: {IN: frames}
