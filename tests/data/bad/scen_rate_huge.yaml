# dx1: 1e160 (line 8): a kinetic energy of 1e320.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
initial:
  dx1: 1e160
