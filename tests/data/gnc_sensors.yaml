# Sensors on the rigid test body, the base held by the built-in attitude PD.
format: flexmb-scenario
version: 1
model: gnc_rigid.yaml
t_final: 2
dt: 0.01
integrator: rk4
initial:
  dgammabase: 0.01
  dtheta1: 0.2
sensors:
  seed: 7
  gyro1: {type: gyro, rate_hz: 50, arw: 1e-5, bias_instability: 1e-5, bias_time: 100, quantization: 1e-7}
  st1: {type: star_tracker, rate_hz: 10, delay: 0.02, noise: [1e-5, 1e-5, 5e-5], outages: [[0.5, 0.8]]}
  enc1: {type: encoder, coord: theta1, rate_hz: 100, resolution: 1e-4}
controller:
  rate_hz: 50
  delay: 0.02
  attitude: {kp: 100, kd: 200, star_tracker: st1, gyro: gyro1}
