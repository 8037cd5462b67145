# theta1: 60 is in radians (line 8): more than a full turn, a warning names theta1_deg.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
initial:
  theta1: 60
