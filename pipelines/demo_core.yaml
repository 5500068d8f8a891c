# The core runtime's demo: a synthetic camera feeds two branches that meet again.
# Run:  gestureflow run pipelines/demo_core.yaml --stats
name: demo_core
threads: auto

streams:
  frames: {policy: block, capacity: 8}

nodes:
  - id: camera
    type: SyntheticSource
    params: {count: 300, width: 640, height: 480, pattern: moving_disc}
    outputs: {FRAME: frames}

  - id: slow_branch
    type: Identity
    params: {sleep_ms: 1}
    inputs: {IN: frames}
    outputs: {OUT: delayed}

  - id: mix
    type: Blend
    params: {alpha: 0.5}
    inputs: {A: frames, B: delayed}
    outputs: {OUT: mixed}

  - id: mask
    type: Threshold
    params: {threshold: 100, invert: true}
    inputs: {FRAME: mixed}
    outputs: {MASK: dark}

  - id: count
    type: FrameCounter
    inputs: {FRAME: mixed, MASK: dark}
