# Variant of circle_quintic.yaml with 0.5 % modal damping on the wing modes (models/post_impact_flex_damped.yaml);
# everything else as there.
# Manipulating the target along a circle (paper §6.2, Figs. 32-35; conventions §8),
# quintic phi(t) (eq. 136-138, a5 = +6 (phi_f - phi_0)/tf^5 (conventions §6)), FE-derived wing modes (plate clamped along its root edge).
# The target centroid C'10 follows the circle of eq. 129-133 (centre [4.7, 3.95, 1.0] m, radius
# 1 m, in the base frame O1), phi from 360 deg to 0 in 75 s, the target's orientation constant
# relative to O1; joint trajectories by inverse kinematics relative to O1, imposed exactly;
# then the joints lock; simulated to 100 s. Base free-floating, solar-wing hinges held at 0.
format: flexmb-scenario
version: 1
model: ../post_impact_flex_damped.yaml
t_final: 100
dt: 0.01
integrator: gill
output_every: 2
initial:                      # Theta0 of eq. 131 (the IK puts the target exactly on the circle)
  theta1_deg: 7.675
  theta2_deg: 90.372
  theta3_deg: -86.418
  theta4_deg: 98.283
  theta5_deg: 75.378
  theta6_deg: -97.684
  theta7_deg: 87.218
mission:
  joints: [theta1, theta2, theta3, theta4, theta5, theta6, theta7]
  plan:
    type: circle
    profile: quintic
    duration: 75
    center: [4.7, 3.95, 1.0]  # eq. 129, in O1
    radius: 1.0               # eq. 130
    phi_start_deg: 360        # eq. 134 / 136
    phi_end_deg: 0
    task_body: B10p           # the target centroid frame C'10 (welded to B10)
    ik: {damping: 1.0e-4, nullspace_gain: 1.0, tolerance_m: 1.0e-9, tolerance_rad: 1.0e-9, sample_dt: 0.05}
  control: {mode: prescribed}
  lock_after_motion: true
  hold: [q2, q3, q11, q12]
  base: {mode: free}
