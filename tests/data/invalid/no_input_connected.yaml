nodes:
  - id: src
    type: SyntheticSource
    outputs: {FRAME: frames}
  - id: results
    type: ResultsWriter
    params: {path: out.jsonl}
