# Pipeline P1's baseline as published: the same segmentation and features, template matching instead of the
# SVM (per-class templates, nearest by the Hu-moment distance of cv::matchShapes). Six gestures, finger counts 0..5.
# On the sign-language digits (../shared beside the repository, or --set data.path=/your/copy/Dataset), evaluated on held-out persons.
#   1. train (writes the model, then scores the test persons):
#        gestureflow train pipelines/p1_template.yaml --split person
#   2. run on the test persons, results in out/p1_template/results.jsonl:
#        gestureflow run pipelines/p1_template.yaml
# The person of an image is its file number in blocks of 10 (IMG_1118..1127 = one person, and so on).
name: p1_template
include: [include/p1_core.yaml]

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

  - id: template
    type: TemplateClassifier
    params: {model: out/models/p1_template.model}
    inputs: {FEATURES: p1.features}
    outputs: {GESTURE: p1.gesture}

  - id: results
    type: ResultsWriter
    params: {path: out/p1_template/results.jsonl, pipeline: p1_template}
    inputs: {FRAME: frames, GESTURE: p1.gesture, MASK: p1.skin}
