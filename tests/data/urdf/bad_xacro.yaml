format: flexmb-model
version: 1
urdf:
  - file: bad_xacro.urdf
    parent: B0
