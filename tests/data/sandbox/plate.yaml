format: flexmb-structure
version: 1
geo: plate.geo
mesh_size: 0.1
materials:
  al: {youngs: 7e10, poisson: 0.3, density: 2700}
groups:
  plate: {shell: {thickness: 0.002, material: al}}
  root: {clamp: true}
modes: 3
