# 'thetaa1_deg' (line 8): no such coordinate; theta1 is.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
initial:
  thetaa1_deg: 10
