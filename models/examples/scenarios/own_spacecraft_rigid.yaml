# The rigid-panel spacecraft (../own_spacecraft_rigid.yaml) under constant joint torques for
# 2 s, from a bent, moving arm on a slowly tumbling bus: the scenario of the MuJoCo
# cross-check (docs/own_spacecraft.md):
#   build/flexmb_vs_mujoco models/examples/scenarios/own_spacecraft_rigid.yaml --check-only
format: flexmb-scenario
version: 1
model: ../own_spacecraft_rigid.yaml
t_final: 2
dt: 0.002                     # the joint damping on the light wrist links is fast:
                              #   |lambda| = 554 1/s (flexmb info), |lambda| dt = 1.1
integrator: gill
initial:
  iiwa_joint_2_deg: 30
  iiwa_joint_4_deg: -60
  iiwa_joint_6_deg: 45
  dbus_roll: 0.01             # rates (rad/s): the bus tumbles slowly, the arm moves
  dbus_yaw: -0.02
  diiwa_joint_1: 0.2
  diiwa_joint_3: -0.3
  diiwa_joint_5: 0.4
inputs:                       # N m on the joints (hinge names or coordinates)
  iiwa_joint_1: 0.5
  iiwa_joint_2: -1
  iiwa_joint_4: 1.5
  sada_l: 0.5                 # the solar-array drives turn the panels
  sada_r: -0.5
