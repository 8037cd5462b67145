# The own spacecraft with two deployable solar arrays (../own_spacecraft_array.yaml,
# docs/own_spacecraft.md): the mission of own_spacecraft.yaml (the KUKA iiwa goes from
# straight up to a working pose over 4 s, cubic joint trajectories imposed exactly, then every
# joint locks), simulated to 20 s so the arrays' residual vibration shows. The bus floats
# freely; the solar-array drives hold the arrays at 0.
format: flexmb-scenario
version: 1
model: ../own_spacecraft_array.yaml
t_final: 20
dt: 0.005                     # flexmb info: f_max = 26.2 Hz, dt_max_stable = 0.0172 s
integrator: gill
output_every: 4               # a row every 0.02 s
mission:
  joints: [iiwa_joint_1, iiwa_joint_2, iiwa_joint_3, iiwa_joint_4, iiwa_joint_5,
           iiwa_joint_6, iiwa_joint_7]
  plan:
    type: joint
    profile: cubic            # zero rates at both ends (paper eq. 126-128)
    duration: 4
    final_deg: [90, 60, 0, -70, 0, 50, 0]   # within every joint's URDF limits
  control: {mode: prescribed}
  lock_after_motion: true
  hold: [sada_l, sada_r]      # the panels' drive hinges, held at their initial angle
  base: {mode: free}
