nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: pass
    type: Identity
    params:
      sleep_msec: 5
    inputs: {IN: frames}
