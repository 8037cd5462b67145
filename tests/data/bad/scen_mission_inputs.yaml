# A mission with inputs (line 15): the mission's control computes every torque.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
mission:
  joints: [theta1, theta2, theta3, theta4, theta5, theta6, theta7]
  plan:
    type: joint
    duration: 0.05
    final_deg: [90, 90, -80, -100, 90, 0, 90]
  control: {mode: prescribed}
  lock_after_motion: true
inputs:
  H4: 1
