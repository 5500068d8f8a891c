nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: thr
    type: Threshold
    inputs: {FRAME: frames}
    outputs: {MASK: mask}
  - id: pass
    type: Identity
    inputs: {IN: mask}
