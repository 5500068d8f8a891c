# The robust pipeline's recognition up to the features (docs/robust.md), without a source or a classifier: reads
# `frames`, produces rb.faces, rb.skin, rb.hand, rb.regions, rb.poses and rb.features. FaceDetect (Debian's
# opencv-data cascade) -> SkinAdaptive (a Bayes (Cb,Cr) ratio adapted to the person) -> HandSelect (faces out, wrist
# cut, hand score) -> HandShapeFeatures (HOG of the hand's silhouette and grey levels, finger rings, extents).
# Paths are relative to the repository root (run from there), like every shipped pipeline.
nodes:
  - id: rb_faces
    type: FaceDetect
    inputs: {FRAME: frames}
    outputs: {FACES: rb.faces}

  - id: rb_skin
    type: SkinAdaptive
    # The skin prior learned from the UCI skin table in ../shared (fitted on first use, then loaded); without
    # ../shared, fit your own: gestureflow fit-skin-hist TABLE --out out/models/skin_hist.model
    params: {model: out/models/skin_hist.model, fit_from: ../shared/data/uci-skin/Skin_NonSkin.txt}
    inputs: {FRAME: frames, FACES: rb.faces}
    outputs: {MASK: rb.skin}

  - id: rb_hand
    type: HandSelect
    inputs: {MASK: rb.skin, FACES: rb.faces}
    outputs: {MASK: rb.hand, REGIONS: rb.regions, POSES: rb.poses}

  - id: rb_shape
    type: HandShapeFeatures
    inputs: {REGIONS: rb.regions, POSES: rb.poses, MASK: rb.hand, FRAME: frames}
    outputs: {FEATURES: rb.features}
