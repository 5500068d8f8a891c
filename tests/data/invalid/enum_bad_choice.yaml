nodes:
  - id: src
    type: SyntheticSource
    params: {pattern: moving_dsc}
    outputs: {FRAME: frames}
