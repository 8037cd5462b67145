# The own spacecraft (own_spacecraft.yaml) with rigid panels: the model flexmb export-mjcf
# writes for MuJoCo, in flexmb's own terms, so that tools/mujoco_compare (flexmb_vs_mujoco)
# can run both engines on it (docs/own_spacecraft.md, "Cross-check with MuJoCo"). Everything
# but the two panels is own_spacecraft.yaml's.
format: flexmb-model
version: 1
name: "own spacecraft, rigid panels"
bodies:
  - name: BUS                 # rigid bus, 500 kg
    mass: 500
    com: [0.02, -0.015, -0.04]    # centroid in the bus frame (m): off the geometric centre
    # inertia about the centroid, bus axes (kg m^2): [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], the
    # tensor's elements (Ixy = -sum m x y), products of inertia from an uneven equipment layout
    inertia: [273, 281, 214, 4.2, -6.5, 2.8]
  - name: PANEL_L             # the panel's undeformed rigid equivalent (flexmb info of
    mass: 28.8                #   own_spacecraft.yaml: the FE nodes' mass, centroid and inertia)
    com: [0, 0, 3]
    inertia: [86.7, 96.6, 9.9]
  - name: PANEL_R
    mass: 28.8
    com: [0, 0, 3]
    inertia: [86.7, 96.6, 9.9]
hinges:
  - name: FLOAT               # the bus floats freely: 6 coordinates, position of the bus
    type: free                #   frame's origin and its x-y-z Euler angles (conventions §3)
    parent: B0
    child: BUS
    coords: [bus_x, bus_y, bus_z, bus_roll, bus_pitch, bus_yaw]
  - name: SADA_L              # solar-array drive: the panel turns about its own length (its z)
    type: revolute
    parent: BUS
    child: PANEL_L
    p: [0, 1.1, 0]            # hinge point on the bus (bus frame): 0.3 m out from the +y face
    D0: P1                    # panel frame in the bus frame: panel z (length) = bus +y,
                              #   panel x (width) = bus z, panel y (face normal) = bus x
    coord: sada_l
  - name: SADA_R
    type: revolute
    parent: BUS
    child: PANEL_R
    p: [0, -1.1, 0]
    D0: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]   # panel z = bus -y, x = bus z, y = bus -x
    coord: sada_r
urdf:
  - file: arms/kuka_iiwa14.urdf   # the arm's links and joints (7 revolute, damping 0.5)
    parent: BUS               # its root link is welded to the bus ...
    origin: {xyz: [0, 0, 1.0], rpy: [0, 0, 0]}   # ... on the top face, axes of the bus
# the end effector: the tool flange, 0.045 m along the last link's z (the URDF's iiwa_link_ee)
end_effector: {body: iiwa_link_7, offset: [0, 0, 0.045]}
