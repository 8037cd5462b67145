# A model made only of a URDF file: the arm on the inertial frame.
format: flexmb-model
version: 1
urdf:
  - file: arm.urdf
    parent: B0
    origin: {xyz: [0.9, 1.1, 0], rpy: [0, 0, 0.3]}
