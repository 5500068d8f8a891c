nodes:
  - type: SyntheticSource
    outputs: {FRAME: frames}
  - id: pass
    inputs: {IN: frames}
  - just a string
