streams:
  frames: {policy: lastest, capacity: 0}
  mask: {policy: block, size: 4}
  preview: {policy: latest, capacity: 3}
nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: pass
    type: Identity
    inputs: {IN: frames}
    outputs: {OUT: preview}
