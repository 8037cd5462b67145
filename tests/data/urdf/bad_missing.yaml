format: flexmb-model
version: 1
urdf:
  - file: bad_missing.urdf
    parent: B0
