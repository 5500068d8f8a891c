include:
  - sub/not_there.yaml
nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
