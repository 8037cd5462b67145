# An L-shaped boom of shells and a beam (l_boom.geo), clamped at its root hinge: the appendage
# a new user meshes with Gmsh and bolts onto a bus (tests/vis/test_vtk_elements.py).
format: flexmb-structure
version: 1
geo: l_boom.geo
mesh_size: 0.1
materials:
  alu: {youngs: 7e10, poisson: 0.33, density: 2700}
  cfrp: {youngs: 6e10, poisson: 0.3, density: 1600}
groups:
  root: {hinge: true}
  leg: {beam: {material: alu, orientation: [1, 0, 0], tube: {outer_diameter: 0.04, wall: 0.002}}}
  panel_a: {shell: {thickness: 0.003, material: cfrp}}
  panel_b: {shell: {thickness: 0.003, material: cfrp}}
  corner: {ignore: true}
  sensor: {rigid: {to: corner}, mass: {mass: 0.3}}   # a point mass off the panels
  tip: {tip: true}
modes: 4
damping: 0.01
