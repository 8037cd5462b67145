# refine_max_iterations: 1000000000 (line 7): bounded at 1000.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
refine_max_iterations: 1000000000
