# A flexible body whose modal file declares 10,000,000 nodes and 10,000 modes.
format: flexmb-model
version: 1
bodies:
  - {name: B1, mass: 100, inertia: [10, 10, 10]}
  - name: B2
    flexible: {modal: modal_declared_huge.fmbmodal.yaml}
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
  - {name: H2, type: revolute, parent: B1, child: B2}
