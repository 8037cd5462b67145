# Mode 2 has a negative frequency (line 8): the file parses; the compiler rejects it.
format: flexmb-modal
version: 1
units: {length: m, mass: kg, frequency: Hz}
description: "test fixture: two lumped masses on a line along +z"
n_nodes: 2
n_modes: 2
frequencies_hz: [0.85, -5.31]
damping_ratios: [0.01, 0.02]
hinge:
  point: [0, 0, 0]
  phi_t: [[0, 0], [0, 0], [0, 0]]
  phi_r: [[0, 0], [0, 0], [0, 0]]
nodes:
  - [0.5, 0.25, 1.0, 4.0]
  - [-0.5, 0.75, 2.0, 4.0]
modes:
  - [0, 0, 0.3, 0.4, 0, 0]
  - [0, 0, 0.4, -0.3, 0, 0]
