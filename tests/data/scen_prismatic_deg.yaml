# scen_prismatic.yaml with the slide given in degrees: refused at its line.
format: flexmb-scenario
version: 1
model: model_prismatic.yaml
t_final: 1
dt: 0.01
integrator: rk4
initial:
  s1_deg: 0.3
  ds1: -0.1
inputs:
  H1: 4
