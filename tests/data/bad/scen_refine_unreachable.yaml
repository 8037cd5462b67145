# refine_epsilon: 1e-300 (line 9) is below round-off: the Gauss solve of an ill-conditioned Z
# fails with the residual it reached.
format: flexmb-scenario
version: 1
model: model_ill.yaml
t_final: 0.1
dt: 0.01
solver: gauss
refine_epsilon: 1e-300
refine_max_iterations: 20
initial: {q2: 0.3, q3: 0.5, dq2: 1, dalpha1: 0.1}
inputs: {H2: 1, H3: 1}
