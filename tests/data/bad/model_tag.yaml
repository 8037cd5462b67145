# A tagged mass (line 6): '!!str 100' is a string, not the number 100.
format: flexmb-model
version: 1
bodies:
  - name: B1
    mass: !!str 100
    inertia: [10, 10, 10]
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
