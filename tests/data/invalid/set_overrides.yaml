# Valid as written; the --set arguments in set_overrides.args make it invalid.
nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: mask
    type: Threshold
    inputs: {FRAME: frames}
