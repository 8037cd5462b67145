# A spacecraft of one's own (docs/own_spacecraft.md): a free-floating rigid bus, two flexible
# solar panels on solar-array drive hinges and a KUKA LBR iiwa 14 arm read from its URDF file.
#
# Bus frame (BUS): origin at the geometric centre of the 1.6 x 1.6 x 2.0 m box, x forward,
# z up (the arm's mounting face is z = +1.0), panels along +y and -y. SI units, radians
# (docs/conventions.md §1); every vector below is in the frame named in its comment.
format: flexmb-model
version: 1
name: "own spacecraft: bus, two flexible panels, KUKA iiwa 14"
bodies:
  - name: BUS                 # rigid bus, 500 kg
    mass: 500
    com: [0.02, -0.015, -0.04]    # centroid in the bus frame (m): off the geometric centre
    # inertia about the centroid, bus axes (kg m^2): [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], the
    # tensor's elements (Ixy = -sum m x y), products of inertia from an uneven equipment layout
    inertia: [273, 281, 214, 4.2, -6.5, 2.8]
  - name: PANEL_L             # solar panel on the +y side: 6 m x 2 m x 20 mm, 28.8 kg
    flexible:
      modal: wings/panel.fmbmodal.yaml   # flexmb modal output (4 modes, 0.5 % damping)
      tip_point: [0, 0, 6]    # the outer edge's centre, panel frame: its y deflection is
                              #   the CSV column tipPANEL_L_y
  - name: PANEL_R             # solar panel on the -y side, the same file
    flexible:
      modal: wings/panel.fmbmodal.yaml
      tip_point: [0, 0, 6]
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
