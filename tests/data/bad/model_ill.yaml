# Light links on a heavy base: Z is ill-conditioned (scen_refine_unreachable.yaml).
format: flexmb-model
version: 1
bodies:
  - {name: B1, mass: 1e9, inertia: [1e9, 1e9, 1e9]}
  - {name: B2, mass: 0.1, inertia: [0.1, 0.1, 0.1]}
  - {name: B3, mass: 0.1, inertia: [0.1, 0.1, 0.1]}
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
  - {name: H2, type: revolute, parent: B1, child: B2, p: [1, 0, 0], a: [1, 0, 0]}
  - {name: H3, type: revolute, parent: B2, child: B3, p: [1, 0, 0], a: [1, 0, 0], D0: P1}
