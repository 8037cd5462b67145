# Monte Carlo of the capture: the target's tumble rate about its z axis and the grasp
# offset (lateral start offset of the nozzle frame in the gripper frame), 200 samples; the
# distribution of the impact loads (peak contact force, capture impulse) and of the
# post-capture tip deflections.
# Run: flexmb sweep models/studies/capture_monte_carlo.yaml -o out/capture_mc -j 2
format: flexmb-study
version: 1
scenario: ../scenarios/capture.yaml
random:
  seed: 20240601
  samples: 200
  params:
    target.angular_velocity_deg[2]: {uniform: [-0.5, 0.5]}
    target.start.offset[1]: {normal: [0.004, 0.01]}
