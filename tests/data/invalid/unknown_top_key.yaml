name: typo
node:
  - id: src
    type: SyntheticSource
