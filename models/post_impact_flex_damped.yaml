# The post-impact system of post_impact_flex.yaml with 0.5 % modal damping on every kept wing
# mode (damping_ratios: 0.005), a variant the paper leaves open (it gives no damping).
format: flexmb-model
version: 1
name: "post-impact space robot and target, flexible wings, 0.5 % modal damping"
bodies:
  - name: B1                  # robot base, centroid frame O1
    mass: 1500
    inertia: [150, 150, 150]
  - name: B2  # solar wing, flexible: FE modes of the plate clamped along its root edge
    flexible:
      modal: wings/robot_wing.fmbmodal.yaml
      modes: 3
      damping_ratios: [0.005, 0.005, 0.005]
      tip_point: [0, 0, 8.88]
  - name: B3  # solar wing, flexible: FE modes of the plate clamped along its root edge
    flexible:
      modal: wings/robot_wing.fmbmodal.yaml
      mirror: z                 # points along -z (conventions §4)
      modes: 3
      damping_ratios: [0.005, 0.005, 0.005]
      tip_point: [0, 0, -8.88]
  - name: B4                  # link 1
    mass: 15
    inertia: [1, 1, 1]
  - name: B5                  # link 2
    mass: 15
    inertia: [1, 1, 1]
  - name: B6                  # link 3
    mass: 30
    inertia: [2, 2, 2]
  - name: B7                  # link 4
    mass: 30
    inertia: [2, 2, 2]
  - name: B8                  # link 5
    mass: 15
    inertia: [1, 1, 1]
  - name: B9                  # link 6
    mass: 15
    inertia: [1, 1, 1]
  - name: B10                 # link 7 (end-effector link)
    mass: 30
    inertia: [2, 2, 2]
  - name: B10p                # target base B'10, centroid frame C'10 (welded to B10)
    mass: 5000
    inertia: [300, 300, 300]
  - name: B11  # solar wing, flexible: FE modes of the plate clamped along its root edge
    flexible:
      modal: wings/target_wing.fmbmodal.yaml
      modes: 3
      damping_ratios: [0.005, 0.005, 0.005]
      tip_point: [0, 0, 16.262]
  - name: B12  # solar wing, flexible: FE modes of the plate clamped along its root edge
    flexible:
      modal: wings/target_wing.fmbmodal.yaml
      mirror: z                 # points along -z (conventions §4)
      modes: 3
      damping_ratios: [0.005, 0.005, 0.005]
      tip_point: [0, 0, -16.262]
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
  - name: W10                 # capture: target base welded to the end-effector link
    type: fixed
    parent: B10
    child: B10p
    D0: P1
    p: [0, 0, 0.44]           # end-effector point E = b10
    a: [1.8, 0, 0]            # C'10 from E, target frame
  - name: H11                 # target wing hinges, placed in the target frame
    type: revolute
    parent: B10p
    child: B11
    D0: P1
    p: [0, 1.05, 0]
    a: [0, 0, 0]
    coord: q11
  - name: H12
    type: revolute
    parent: B10p
    child: B12
    D0: P1
    p: [0, -1.05, 0]
    a: [0, 0, 0]
    coord: q12
end_effector: {body: B10, offset: [0, 0, 0.44]}
