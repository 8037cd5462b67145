# A mass of 1e300 kg (line 6): its products with rates squared overflow.
format: flexmb-model
version: 1
bodies:
  - name: B1
    mass: 1e300
    inertia: [10, 10, 10]
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
