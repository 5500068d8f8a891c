# The robust pipeline with MediaPipe's hand-landmark model in place of the shape features (docs/robust.md): the same
# face, skin and hand stages (include/robust_core.yaml) find the hand and its palm; HandLandmarks crops it upright
# about the palm, runs the model (npm @mediapipe/hands, fetched by tools/fetch_models.sh) and gives 20 landmarks in
# the hand's frame; an SVM trained on them answers 0-5.
#   gestureflow train pipelines/robust_landmarks.yaml --split person      (writes out/models/robust_landmarks.model)
#   gestureflow compare --dataset ../shared/data/sign-language-digits/Dataset --classes 0,1,2,3,4,5 \
#       --train-split person --retrain pipelines/robust_landmarks.yaml pipelines/robust.yaml
name: robust_landmarks
include:
  - file: include/robust_core.yaml
    params: {rb_hand: {track: false}}   # unrelated images: no tracking from one to the next
    replace:
      rb_shape: {type: HandLandmarks}

nodes:
  - id: data
    type: ImageFolderSource
    params:
      path: ../shared/data/sign-language-digits/Dataset
      classes: ["0", "1", "2", "3", "4", "5"]
      split: test
      split_by: group
      group_regex: 'IMG_(\d+)'
      group_size: 10
      group_origin: 1118
    outputs: {FRAME: frames}

  - id: rb_svm
    type: SvmClassifier
    params: {model: out/models/robust_landmarks.model, min_score: 0.3}
    inputs: {FEATURES: rb.features}
    outputs: {GESTURE: rb.gesture}

  - id: results
    type: ResultsWriter
    params: {path: out/robust_landmarks/results.jsonl, pipeline: robust_landmarks}
    inputs: {FRAME: frames, GESTURE: rb.gesture, MASK: rb.skin}
