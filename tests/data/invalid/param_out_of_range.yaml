nodes:
  - id: src
    type: SyntheticSource
    params: {width: 8, fps: 0}
    outputs: {FRAME: frames}
  - id: mask
    type: Threshold
    params: {threshold: 256}
    inputs: {FRAME: frames}
