# The rotating cantilever of Kane, Ryan and Banerjee (J. Guidance 10(2), 1987): a uniform beam
# L = 10 m, rho A = 1.2 kg/m, EI = 14,000 N m^2 (EA = 2.8e7 N), clamped at its root on the axis
# of a hub B1 that turns about the inertial z axis (hinge H1, prescribed in the spin-up
# scenarios). The beam B2 is held to the hub by H2 (prescribed: hold), so its floating frame is
# the hub frame: the beam lies along x, turns about z, and tip2_y is the lateral tip
# displacement in the hub frame, positive in the direction of rotation. Its modes (8: bending
# along y and z, 4 each) and the geometric stiffness of its load cases come from
# beams/krb_beam.fmbmodal.yaml (flexmb modal --beam, docs/stiffening.md). Geometric stiffening
# on; krb_beam_linear.yaml is the same model with the linear modes alone.
format: flexmb-model
version: 1
name: "Kane-Ryan-Banerjee rotating beam, geometric stiffening"
bodies:
  - name: B1                  # hub (its motion is prescribed: its inertia does not matter)
    mass: 1
    inertia: [1, 1, 1]
  - name: B2                  # the beam, floating frame at the root, along x
    flexible:
      modal: beams/krb_beam.fmbmodal.yaml
      tip_point: [10, 0, 0]
      geometric_stiffening: true
hinges:
  - name: H1                  # hub about the inertial z axis
    type: revolute
    parent: B0
    child: B1
    coord: q1
  - name: H2                  # beam root on the hub, held at 0 (prescribed)
    type: revolute
    parent: B1
    child: B2
    coord: q2
