nodes:
  - id: a
    type: Identity
    inputs: {IN: x}
    outputs: {OUT: y}
