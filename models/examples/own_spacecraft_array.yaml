# The own spacecraft (own_spacecraft.yaml, docs/own_spacecraft.md) with two of the shipped
# deployable solar arrays (models/structures/solar_array.*: a CFRP yoke and three hinged
# honeycomb panels, 6.46 kg, 8 modes from 0.86 Hz, made by `flexmb modal` from a Gmsh
# structure) instead of the two plate panels; bus and arm unchanged.
#
# Bus frame (BUS): origin at the geometric centre of the 1.6 x 1.6 x 2.0 m box, x forward,
# z up (the arm's mounting face is z = +1.0), arrays along +y and -y. SI units, radians
# (docs/conventions.md §1); every vector below is in the frame named in its comment.
format: flexmb-model
version: 1
name: "own spacecraft: bus, two deployable solar arrays, KUKA iiwa 14"
bodies:
  - name: BUS                 # rigid bus, 500 kg
    mass: 500
    com: [0.02, -0.015, -0.04]    # centroid in the bus frame (m): off the geometric centre
    # inertia about the centroid, bus axes (kg m^2): [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], the
    # tensor's elements (Ixy = -sum m x y), products of inertia from an uneven equipment layout
    inertia: [273, 281, 214, 4.2, -6.5, 2.8]
  - name: ARRAY_L             # solar array on the +y side. Its frame (the structure's): the
    flexible:                 #   root hinge at the origin, deployed along z, panels 1.6 m
                              #   wide along x, face normal y
      modal: ../structures/solar_array.fmbmodal.yaml   # relative to this file (installed too)
      modes: 4                # the first four of its 8: the panels folding on their hinges
                              #   and bending, 0.86 to 12.8 Hz. Modes 5 and 7 twist the yoke
                              #   arm, a near-rigid turn about z: the drive's own axis. On a
                              #   drive hinge they would add the tube's stiff twist against
                              #   its small inertia (229 Hz and 1380 Hz coupled, flexmb info),
                              #   and steps below 0.3 ms.
      damping_ratios: [0.005, 0.005, 0.005, 0.005]   # the file has none: 0.5 % each
      tip_point: [0.8, 0, 3.6]   # the outer panel's far corner, the structure's tip: its y
                                 #   deflection is the CSV column tipARRAY_L_y
  - name: ARRAY_R             # solar array on the -y side, the same file
    flexible:
      modal: ../structures/solar_array.fmbmodal.yaml
      modes: 4
      damping_ratios: [0.005, 0.005, 0.005, 0.005]
      tip_point: [0.8, 0, 3.6]
hinges:
  - name: FLOAT               # the bus floats freely: 6 coordinates, position of the bus
    type: free                #   frame's origin and its x-y-z Euler angles (conventions §3)
    parent: B0
    child: BUS
    coords: [bus_x, bus_y, bus_z, bus_roll, bus_pitch, bus_yaw]
  - name: SADA_L              # solar-array drive at the yoke root (the structure's clamped
    type: revolute            #   hinge point): the array turns about its own length (its z)
    parent: BUS
    child: ARRAY_L
    p: [0, 0.8, 0]            # hinge point on the bus (bus frame): on the +y face
    D0: P1                    # array frame in the bus frame: array z (length) = bus +y,
                              #   array x (width) = bus z, array y (face normal) = bus x
    coord: sada_l
  - name: SADA_R
    type: revolute
    parent: BUS
    child: ARRAY_R
    p: [0, -0.8, 0]
    D0: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]   # array z = bus -y, x = bus z, y = bus -x
    coord: sada_r
urdf:
  - file: arms/kuka_iiwa14.urdf   # the arm's links and joints (7 revolute, damping 0.5)
    parent: BUS               # its root link is welded to the bus ...
    origin: {xyz: [0, 0, 1.0], rpy: [0, 0, 0]}   # ... on the top face, axes of the bus
# the end effector: the tool flange, 0.045 m along the last link's z (the URDF's iiwa_link_ee)
end_effector: {body: iiwa_link_7, offset: [0, 0, 0.045]}
