# 'thetaa2' (line 10): no such column; theta2 is.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
columns:
  - t
  - theta1
  - thetaa2
