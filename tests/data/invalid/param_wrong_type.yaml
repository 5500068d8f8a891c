nodes:
  - id: src
    type: SyntheticSource
    params: {count: many, live: sometimes}
    outputs: {FRAME: frames}
  - id: pass
    type: Identity
    params: {sleep_ms: [1, 2]}
    inputs: {IN: frames}
