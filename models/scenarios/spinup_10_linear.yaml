# Spin-up of the Kane-Ryan-Banerjee beam (docs/stiffening.md) to Omega_s = 10 rad/s: the hub
# H1 follows Omega(t) = (Omega_s/T)[t - (T/2 pi) sin(2 pi t/T)] for t <= T = 15 s, Omega_s
# after; the beam root H2 is held. Model: ../krb_beam_linear.yaml (linear modes, stiffening off).
# tip2_y: the lateral tip displacement in the hub frame (m), positive in the direction of
# rotation (a lagging tip is negative).
format: flexmb-scenario
version: 1
model: ../krb_beam_linear.yaml
t_final: 30
dt: 0.002
integrator: gill
output_every: 10              # every 0.02 s
prescribed:
  H1: {spinup: {rate: 10, ramp_time: 15}}
  H2: hold
columns: [t, q1, dq1, a2_1, a2_3, a2_5, tip2_y, energy_kinetic, energy_elastic, work_input]
