# Several unrelated mistakes: validation reports all of them in one pass, in file order.
name: many
nodes:
  - id: camera
    type: SyntheticSource
    params: {count: 10, width: 4}
    outputs: {FRAME: frames}
  - id: skin
    type: Thresold
    inputs: {FRAME: frames}
    outputs: {MASK: mask}
  - id: pass
    type: Identity
    params: {sleep: 1}
    inputs: {IN: frames}
    outputs: {OUT: passed}
  - id: mix
    type: Blend
    inputs: {A: passed, B: pased}
  - id: camera
    type: SyntheticSource
    outputs: {FRAME: frames}
