threads: many
stall_timeout: -1
nodes:
  - id: src
    type: SyntheticSource
    on_error: ignore
    outputs: {FRAME: frames}
