# B2 and B3 take modal_clamped.fmbmodal.yaml as read: one parse, one object that both bodies
# own a reference of; B4 mirrors it and B5 replaces its frequencies: each gets its own copy.
format: flexmb-model
version: 1
bodies:
  - name: B1
    mass: 100
    inertia: [10, 20, 30]
  - name: B2
    flexible: {modal: modal_clamped.fmbmodal.yaml}
  - name: B3
    flexible: {modal: modal_clamped.fmbmodal.yaml}
  - name: B4
    flexible: {modal: modal_clamped.fmbmodal.yaml, mirror: z}
  - name: B5
    flexible: {modal: modal_clamped.fmbmodal.yaml, frequencies_hz: [1, 2]}
hinges:
  - {name: H1, type: free, parent: B0, child: B1}
  - {name: H2, type: revolute, parent: B1, child: B2, p: [1, 0, 0]}
  - {name: H3, type: revolute, parent: B1, child: B3, p: [-1, 0, 0]}
  - {name: H4, type: revolute, parent: B1, child: B4, p: [0, 1, 0]}
  - {name: H5, type: revolute, parent: B1, child: B5, p: [0, -1, 0]}
