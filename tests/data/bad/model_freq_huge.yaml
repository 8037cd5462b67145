# A modal frequency of 1e308 Hz (line 8): K = (2 pi f)^2 overflows.
format: flexmb-model
version: 1
bodies:
  - {name: B1, mass: 100, inertia: [10, 10, 10]}
  - name: B2
    flexible: {modal: modal_on_axis.fmbmodal.yaml,
               frequencies_hz: [1e308]}
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
  - {name: H2, type: revolute, parent: B1, child: B2}
