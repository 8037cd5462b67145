# frequency_hz: 1e308 (line 9): omega = 2 pi f overflows.
format: flexmb-scenario
version: 1
model: ../../../models/pre_impact_rigid.yaml
t_final: 0.1
dt: 0.01
inputs:
  H4: {sine: {amplitude: 1,
             frequency_hz: 1e308}}
