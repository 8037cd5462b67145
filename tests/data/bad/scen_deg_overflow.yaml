# theta1_deg: 1e308 (line 8): times pi/180 it is finite, but the products it enters are not.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
initial:
  theta1_deg: 1e308
