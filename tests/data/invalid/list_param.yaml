nodes:
  - id: gestures
    type: TestGestureSource
    outputs: {GESTURE: g}
  - id: policy
    type: TestSpec
    params:
      model: m.svm
      mean: [117.4, 300]
      labels: fist
      mapping: [forward]
    inputs: {GESTURE: g}
