# A rigid base with a pyramid of four reaction wheels (HR16-class rotors, docs/gnc.md) and a
# one-link arm on a geared joint motor
format: flexmb-model
version: 1
bodies:
  - name: B1
    mass: 500
    inertia: [100, 120, 150]
  - name: B2
    mass: 20
    inertia: [0.1, 2, 2]
    com: [0.6, 0, 0]
hinges:
  - {name: H1, type: free, parent: B0, child: B1, coords: [x1, y1, z1, alpha1, beta1, gamma1]}
  - {name: H2, type: revolute, parent: B1, child: B2, coord: theta1, p: [1.2, 0, 0]}
actuators:
  motors:
    - {name: m1, joint: H2, gear: 100, rotor_inertia: 1e-4, torque_max: 5, speed_max: 0.5}
  wheels:
    - {name: rw1, body: B1, pos: [0.4, 0, 0.2], axis: [0.816496580927726, 0, 0.577350269189626], inertia: 0.2, mass: 8, torque_max: 0.2, speed_max: 628}
    - {name: rw2, body: B1, pos: [0, 0.4, 0.2], axis: [0, 0.816496580927726, 0.577350269189626], inertia: 0.2, mass: 8, torque_max: 0.2, speed_max: 628}
    - {name: rw3, body: B1, pos: [-0.4, 0, 0.2], axis: [-0.816496580927726, 0, 0.577350269189626], inertia: 0.2, mass: 8, torque_max: 0.2, speed_max: 628}
    - {name: rw4, body: B1, pos: [0, -0.4, 0.2], axis: [0, -0.816496580927726, 0.577350269189626], inertia: 0.2, mass: 8, torque_max: 0.2, speed_max: 628, viscous: 1e-4, coulomb: 1e-3}
