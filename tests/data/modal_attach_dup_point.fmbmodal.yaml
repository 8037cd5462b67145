# attachments[1] sits at the point of attachments[0] (line 18).
format: flexmb-modal
version: 1
units: {length: m, mass: kg, frequency: Hz}
description: "test fixture: two lumped masses on a line along +z, with attachments"
n_nodes: 2
n_modes: 2
frequencies_hz: [0.85, 5.31]
damping_ratios: [0.01, 0.02]
hinge:
  point: [0, 0, 0]
  phi_t: [[1, 2], [3, 4], [5, 6]]
  phi_r: [[7, 8], [9, 10], [11, 12]]
attachments:
  - point: [0.5, 0.25, 1.0]
    phi_t: [[0, 0], [0.3, 0.4], [0, 0]]
    phi_r: [[-0.1, -0.2], [0, 0], [0.5, 0.6]]
  - point: [0.5, 0.25, 1.0]
    phi_t: [[0, 0], [0.4, -0.3], [0, 0]]
    phi_r: [[-0.7, 0.8], [0, 0], [1.5, -1.6]]
nodes:
  - [0.5, 0.25, 1.0, 4.0]
  - [-0.5, 0.75, 2.0, 4.0]
modes:
  - [0, 0, 0.3, 0.4, 0, 0]
  - [0, 0, 0.4, -0.3, 0, 0]
