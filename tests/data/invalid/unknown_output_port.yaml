nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames, MASK: m}
  - id: pass
    type: Identity
    inputs: {IN: frames}
    outputs: {OUTPUT: out}
