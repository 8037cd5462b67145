format: flexmb-model
version: 1
urdf:
  - file: bad_mimic.urdf
    parent: B0
