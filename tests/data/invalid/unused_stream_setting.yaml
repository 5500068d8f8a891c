streams:
  frame: {policy: latest}
nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
