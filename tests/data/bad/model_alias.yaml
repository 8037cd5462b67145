# An anchor (line 6) and its alias: refused, never expanded.
format: flexmb-model
version: 1
bodies:
  - {name: B1, mass: 100, inertia: [10, 10, 10]}
  - {name: B2, mass: 10, inertia: &I [1, 1, 1]}
  - {name: B3, mass: 10, inertia: *I}
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
  - {name: H2, type: revolute, parent: B1, child: B2}
  - {name: H3, type: revolute, parent: B1, child: B3}
