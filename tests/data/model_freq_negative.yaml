# B3 replaces its frequency with a negative one (line 18).
format: flexmb-model
version: 1
name: "loader test model"
bodies:
  - name: B1
    mass: 100
    inertia: [10, 20, 30]
  - name: B2
    mass: 2.5
    inertia: [3, 4, 5, 0.1, 0.2, 0.3]
    com: [0, 0.5, 0]
  - name: B3
    flexible:
      modal: modal_clamped.fmbmodal.yaml
      mirror: z
      modes: 1
      frequencies_hz: [-0.5661]
      damping_ratios: [0.005]
      tip_point: [-0.5, 0.75, -2]
  - name: B4
    mass: 1
    inertia: [[2, 0.5, 0], [0.5, 2, 0], [0, 0, 3]]
hinges:
  - name: H1
    type: free
    parent: B0
    child: B1
  - name: H2
    type: revolute
    parent: B1
    child: B2
    D0: [[0, 1, 0], [0, 0, 1], [1, 0, 0]]
    p: [0.9, 1.1, 0]
    a: [0, 0, 0.15]
    coord: theta1
  - name: H3
    type: revolute
    parent: B1
    child: B3
    p: [0, 0, -0.75]
  - name: H4
    type: revolute
    parent: B2
    child: B4
    D0: P2
end_effector: {body: B2, offset: [0, 0, 0.44]}
