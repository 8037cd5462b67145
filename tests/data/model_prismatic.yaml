# A slider: body B1 (2 kg) on a prismatic hinge from the inertial frame, along [0, 3, 4]
# (normalized by the reader), its coordinate s1 in metres.
format: flexmb-model
version: 1
bodies:
  - {name: B1, mass: 2, inertia: [0.1, 0.2, 0.3]}
hinges:
  - name: H1
    type: prismatic
    parent: B0
    child: B1
    axis: [0, 3, 4]
    coord: s1
