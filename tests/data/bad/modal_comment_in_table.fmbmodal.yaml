# A comment at the left margin inside the nodes table (line 18), a third row after it: YAML
# reads three rows for n_nodes 2 and refuses the file, on every line end (a table reader that
# stopped at the comment took two rows, and with LF only).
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
  - [1, 0, 1, 2]
  - [1, 0, -2, 2]
# more nodes
  - [1, 0, 3, 2]
modes:
  - [0, 0.5, 0]
  - [0, 0.5, 0]
