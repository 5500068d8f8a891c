nodes:
  - id: src
    type: SyntheticSource
    params: {count: 3
    outputs: {FRAME: frames}
