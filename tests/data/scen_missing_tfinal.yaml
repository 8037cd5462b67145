# t_final is missing.
format: flexmb-scenario
version: 1
model: model_ok.yaml
dt: 0.005
integrator: rk4
solver: cholesky
refine_epsilon: 1e-10
refine_max_iterations: 7
output_every: 4
columns: [t, theta1, dtheta1]
initial:
  theta1_deg: 60
  dtheta1: 0.25
  z1: 1.5
  dq4_deg: 10
inputs:
  H2: {sine: {amplitude: 10, period: 5}}
  q3: 2
  H4: {sum: [-3, {sine: {amplitude: 1, frequency_hz: 0.5, phase_deg: 90, offset: 0.5}}]}
  B1:
    force: [1, 0, {table: {file: tau.csv, column: tau}}]
    torque: [0, {sine: {amplitude: 2, omega: 3}}, 0]
