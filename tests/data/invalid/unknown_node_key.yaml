nodes:
  - id: src
    type: SyntheticSource
    param: {count: 3}
    outputs: {FRAME: frames}
    on_eror: skip
