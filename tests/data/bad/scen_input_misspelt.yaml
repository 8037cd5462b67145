# An input on 'H44' (line 8): no such hinge; H4 is.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
inputs:
  H44: 1
