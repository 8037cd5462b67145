# The slider of model_prismatic.yaml from s1 = 0.3 m at -0.1 m/s, pushed along its axis by a
# force of 4 N on its hinge: s1(t) = 0.3 - 0.1 t + (4 / 2) t^2 / 2.
format: flexmb-scenario
version: 1
model: model_prismatic.yaml
t_final: 1
dt: 0.01
integrator: rk4
initial:
  s1: 0.3
  ds1: -0.1
inputs:
  H1: 4
