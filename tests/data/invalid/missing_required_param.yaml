nodes:
  - id: gestures
    type: TestGestureSource
    outputs: {GESTURE: g}
  - id: policy
    type: TestSpec
    params: {sigma: 2}
    inputs: {GESTURE: g}
