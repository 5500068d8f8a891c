nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: pass
    type: Identity
    inputs: {IN: frames}
    outputs: {OUT: a}
  - id: pass
    type: Identity
    inputs: {IN: a}
