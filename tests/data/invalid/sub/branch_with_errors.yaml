# Included by include_with_errors.yaml: errors here are reported with this file's name and lines.
nodes:
  - id: mask
    type: Threshold
    params: {threshold: -5}
    inputs: {FRAME: frame}
