# A rigid free body (inertia about its principal axes) with one arm link on a revolute joint:
# the sensors' and the attitude PD's test model.
format: flexmb-model
version: 1
name: "gnc test body"
bodies:
  - name: base
    mass: 500
    inertia: [100, 200, 300]
  - name: link
    mass: 1
    inertia: [0.1, 0.1, 0.1]
    com: [0.5, 0, 0]
hinges:
  - name: H0
    type: free
    parent: B0
    child: base
  - name: J1
    type: revolute
    parent: base
    child: link
    p: [1, 0, 0]
    coord: theta1
