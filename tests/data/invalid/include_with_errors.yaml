include: sub/branch_with_errors.yaml
nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
