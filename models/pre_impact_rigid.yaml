# Pre-impact space robot of Xu et al. (conventions §2-§4), rigid-wing variant:
# base B1, robot solar wings B2 and B3 as rigid plates, manipulator links B4..B10.
# Wing numbers: m = rho L w c = 30 * 8.88 * 2.33 * 0.025, centroid (0, 0, +-L/2) in the wing
# frame, Ixx = m (L^2 + c^2)/12, Iyy = m (L^2 + w^2)/12, Izz = m (w^2 + c^2)/12 (exact values
# rounded once to double).
# Display geometry (geometry: lists; visual only, no mass: the dynamics are those of mass and
# inertia alone; the target's is in the post-impact models). The paper gives no robot bus size
# nor link shapes: chosen here, consistent with the hinge table, are a
# 2.4 x 2.0 x 1.5 m robot bus (wing hinges on its z faces at +-0.75 m, the 2.33 m wing roots
# along x; joint 1 at [0.9, 1.1, 0], 0.1 m off the +y face), links as tubes along their hinge
# offsets (r 0.06 m, the 2.3 m booms of links 3 and 4 r 0.08 m) with a housing on each joint
# axis spanning the two links it joins, and a probe on link 7 ending at E.
format: flexmb-model
version: 1
name: "pre-impact space robot, rigid wings"
bodies:
  - name: B1                  # robot base, centroid frame O1
    mass: 1500
    inertia: [150, 150, 150]
    geometry:
      - {shape: box, size: [2.4, 2.0, 1.5]}   # bus; wing roots on the z faces, arm on +y
  - name: B2                  # robot solar wing, +z, rigid plate; frame at hinge H2
    mass: 15.5178
    inertia: [101.97137557875, 108.990949395, 7.02119025375]
    com: [0, 0, 4.44]
  - name: B3                  # robot solar wing, -z, rigid plate; frame at hinge H3
    mass: 15.5178
    inertia: [101.97137557875, 108.990949395, 7.02119025375]
    com: [0, 0, -4.44]
  - name: B4                  # link 1
    mass: 15
    inertia: [1, 1, 1]
    geometry:
      - {shape: cylinder, size: [0.1, 0.2], pos: [0, 0, -0.15]}   # joint 1 housing, on the bus face
      - {shape: cylinder, size: [0.06, 0.15], pos: [0, 0, -0.075]}
      - {shape: sphere, size: [0.06]}
      - {shape: cylinder, size: [0.06, 0.15], pos: [0.075, 0, 0], rpy: [0, 1.5707963267948966, 0]}   # to joint 2
  - name: B5                  # link 2
    mass: 15
    inertia: [1, 1, 1]
    geometry:
      - {shape: cylinder, size: [0.1, 0.2], pos: [0, 0, -0.15]}   # joint 2 housing
      - {shape: cylinder, size: [0.06, 0.15], pos: [0, 0, -0.075]}
      - {shape: sphere, size: [0.06]}
      - {shape: cylinder, size: [0.06, 0.15], pos: [0, -0.075, 0], rpy: [1.5707963267948966, 0, 0]}   # to joint 3
  - name: B6                  # link 3
    mass: 30
    inertia: [2, 2, 2]
    geometry:
      - {shape: cylinder, size: [0.12, 0.35], pos: [0, -1.15, 0.075]}   # joint 3 housing
      - {shape: cylinder, size: [0.08, 2.3], rpy: [1.5707963267948966, 0, 0]}   # the boom, hinge to hinge
  - name: B7                  # link 4
    mass: 30
    inertia: [2, 2, 2]
    geometry:
      - {shape: cylinder, size: [0.12, 0.5], pos: [0, -1.15, 0.15]}   # joint 4 housing
      - {shape: cylinder, size: [0.08, 2.3], rpy: [1.5707963267948966, 0, 0]}   # the boom
  - name: B8                  # link 5
    mass: 15
    inertia: [1, 1, 1]
    geometry:
      - {shape: cylinder, size: [0.1, 0.5], pos: [0, 0, 0.15]}   # joint 5 housing
      - {shape: cylinder, size: [0.06, 0.15], pos: [0.075, 0, 0], rpy: [0, 1.5707963267948966, 0]}   # to joint 6
  - name: B9                  # link 6
    mass: 15
    inertia: [1, 1, 1]
    geometry:
      - {shape: cylinder, size: [0.1, 0.2], pos: [0, 0, -0.15]}   # joint 6 housing
      - {shape: cylinder, size: [0.06, 0.15], pos: [0, 0, -0.075]}
      - {shape: sphere, size: [0.06]}
      - {shape: cylinder, size: [0.06, 0.15], pos: [0.075, 0, 0], rpy: [0, 1.5707963267948966, 0]}   # to joint 7
  - name: B10                 # link 7 (end-effector link)
    mass: 30
    inertia: [2, 2, 2]
    geometry:
      - {shape: cylinder, size: [0.1, 0.2], pos: [0, 0, -0.25]}   # joint 7 housing
      - {shape: cylinder, size: [0.06, 0.55], pos: [0, 0, 0.025]}
      - {shape: cylinder, size: [0.1, 0.04], pos: [0, 0, 0.32]}   # tool flange
      - {shape: cylinder, size: [0.025, 0.1], pos: [0, 0, 0.39]}   # capture probe
      - {shape: sphere, size: [0.04], pos: [0, 0, 0.44]}   # its tip at E
hinges:                       # conventions §3 hinge table
  - name: H1
    type: free
    parent: B0
    child: B1
    coords: [x1, y1, z1, alpha1, beta1, gamma1]
  - name: H2
    type: revolute
    parent: B1
    child: B2
    D0: E
    p: [0, 0, 0.75]
    a: [0, 0, 0]
    coord: q2
  - name: H3
    type: revolute
    parent: B1
    child: B3
    D0: E
    p: [0, 0, -0.75]
    a: [0, 0, 0]
    coord: q3
  - name: H4                  # joint 1
    type: revolute
    parent: B1
    child: B4
    D0: P1
    p: [0.9, 1.1, 0]
    a: [0, 0, 0.15]
    coord: theta1
  - name: H5                  # joint 2
    type: revolute
    parent: B4
    child: B5
    D0: P2
    p: [0.15, 0, 0]
    a: [0, 0, 0.15]
    coord: theta2
  - name: H6                  # joint 3
    type: revolute
    parent: B5
    child: B6
    D0: P1
    p: [0, -0.15, 0]
    a: [0, 1.15, -0.15]
    coord: theta3
  - name: H7                  # joint 4
    type: revolute
    parent: B6
    child: B7
    D0: E
    p: [0, 1.15, -0.15]
    a: [0, 1.15, -0.15]
    coord: theta4
  - name: H8                  # joint 5
    type: revolute
    parent: B7
    child: B8
    D0: E
    p: [0, 1.15, -0.15]
    a: [0, 0, -0.15]
    coord: theta5
  - name: H9                  # joint 6
    type: revolute
    parent: B8
    child: B9
    D0: P2
    p: [0.15, 0, 0]
    a: [0, 0, 0.15]
    coord: theta6
  - name: H10                 # joint 7
    type: revolute
    parent: B9
    child: B10
    D0: P2
    p: [0.15, 0, 0]
    a: [0, 0, 0.25]
    coord: theta7
end_effector: {body: B10, offset: [0, 0, 0.44]}
