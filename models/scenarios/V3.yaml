# Verification scenario V3 (conventions §7; paper §4.2.2, Fig. 16): post-impact system,
# flexible wings with 3 cantilever modes each, zero damping, modal coordinates 0 at t = 0.
# Same setup as V2 otherwise:
# Base free-floating (no external wrench), no gravity, base pose and all velocities zero,
# manipulator at the capturing configuration (eq. 124), wing hinges and angles at 0.
# Joint torques of Table 4 on H4..H10; the solar-wing hinges turn freely (zero torque).
format: flexmb-scenario
version: 1
model: ../post_impact_flex.yaml
t_final: 20
dt: 0.01
integrator: gill
# path: the default (O(n) articulated-body recursion); the paper's reference path is
# assembly: jourdain with solver: gauss (or --assembly jourdain --solver gauss)
output_every: 1               # every step: 2001 rows including t = 0
initial:                      # Theta0 = [60, 90, 0, -60, 0, -30, 110] deg (eq. 124)
  theta1_deg: 60
  theta2_deg: 90
  theta3_deg: 0
  theta4_deg: -60
  theta5_deg: 0
  theta6_deg: -30
  theta7_deg: 110
inputs:                       # Table 4, N m, t in s
  H4: {sine: {amplitude: 10, period: 5}}                            # 10 sin(2 pi t / 5)
  H5: 2
  H6: -3
  H7: {sine: {amplitude: 5, period: 2}}                             # 5 sin(pi t)
  H8: {sine: {amplitude: 10, period: 4, phase: 0.7853981633974483}}  # 10 sin(pi t/2 + pi/4)
  H9: 3
  H10: 5
  H2: 0                        # solar-wing hinges: zero torque
  H3: 0
  H11: 0
  H12: 0
