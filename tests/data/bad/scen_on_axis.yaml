# The model of a flexible body on its hinge axis: the articulated inertia of H2 is singular.
format: flexmb-scenario
version: 1
model: model_on_axis.yaml
t_final: 0.1
dt: 0.01
inputs: {H2: 1}
