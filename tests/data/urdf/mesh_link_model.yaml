# The one-link URDF with meshes on the inertial frame (the MJCF export's test).
format: flexmb-model
version: 1
urdf:
  - file: mesh_link.urdf
    parent: B0
