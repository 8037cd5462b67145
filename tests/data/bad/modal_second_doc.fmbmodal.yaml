# The tables in a second document (line 13): the file is refused, whatever its line ends.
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
---
nodes:
  - [0, 0, 1, 2]
  - [0, 0, -2, 2]
modes:
  - [0, 0.5, 0]
  - [0, 0.5, 0]
