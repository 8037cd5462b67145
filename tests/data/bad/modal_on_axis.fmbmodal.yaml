# A body whose two nodes lie on the z axis, the axis of the revolute hinge it hangs on: no
# inertia about that axis, the articulated inertia of the hinge is singular.
format: flexmb-modal
version: 1
units: {length: m, mass: kg, frequency: Hz}
n_nodes: 2
n_modes: 1
frequencies_hz: [1.5]
damping_ratios: [0]
hinge:
  point: [0, 0, 0]
  phi_t: [[0], [0], [0]]
  phi_r: [[0], [0], [0]]
nodes:
  - [0, 0, 1, 1]
  - [0, 0, 2, 1]
modes:
  - [0.7071067811865476, 0, 0]
  - [0.7071067811865476, 0, 0]
