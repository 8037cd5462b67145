# A small capture scene: a free base carrying the URDF gripper (its palm's collision shape a mesh), and a free box target.
format: flexmb-model
version: 1
bodies:
  - name: base
    mass: 100
    inertia: [10, 10, 10]
  - name: target
    mass: 20
    inertia: [0.2, 0.2, 0.2]
hinges:
  - name: H1
    type: free
    parent: B0
    child: base
    coords: [x1, y1, z1, alpha1, beta1, gamma1]
  - name: HT
    type: free
    parent: B0
    child: target
    coords: [xt, yt, zt, alphat, betat, gammat]
urdf:
  - file: gripper_mesh.urdf
    parent: base
    origin: {xyz: [0, 0, 0.5]}
