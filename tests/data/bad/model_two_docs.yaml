# Two YAML documents: the second one (line 10) would be ignored.
format: flexmb-model
version: 1
bodies:
  - {name: B1, mass: 100, inertia: [10, 10, 10]}
  - {name: B2, mass: 10, inertia: [1, 1, 1]}
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
  - {name: H2, type: revolute, parent: B1, child: B2, p: [1, 0, 0]}
---
format: flexmb-model
version: 1
