# A hinge whose parent is 'B11' (line 9): B1 exists.
format: flexmb-model
version: 1
bodies:
  - {name: B1, mass: 100, inertia: [10, 10, 10]}
  - {name: B2, mass: 10, inertia: [1, 1, 1]}
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
  - {name: H2, type: revolute, parent: B11, child: B2, p: [1, 0, 0]}
