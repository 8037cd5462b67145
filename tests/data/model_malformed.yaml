# a flow sequence with an extra closing bracket on line 5
format: flexmb-model
version: 1
bodies:
  - {name: B1, mass: [1, 2]], inertia: [1, 1, 1]}
