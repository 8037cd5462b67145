# Declares 10,000,000 nodes and 10,000 modes (lines 6-7) but holds two rows: the counts are
# checked against the tables (line 14) before anything of their size (2.4 TB) is allocated.
format: flexmb-modal
version: 1
units: {length: m, mass: kg, frequency: Hz}
n_nodes: 10000000
n_modes: 10000
frequencies_hz: [1.5]
damping_ratios: [0]
hinge:
  point: [0, 0, 0]
  phi_t: [[0], [0], [0]]
  phi_r: [[0], [0], [0]]
nodes:
  - [0, 0, 1, 2]
  - [0, 0, -2, 2]
modes:
  - [0, 0.5, 0]
  - [0, 0.5, 0]
