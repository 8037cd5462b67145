# The shortest vibration-safe berthing time: the smallest movement time (cubic profile) whose
# residual tip deflection of the robot wing B2 stays under 1 mm and of the target wing B11
# under 20 mm, to 0.5 s, by bracketing and bisection.
# Run: flexmb sweep models/studies/berthing_safe_time.yaml -o out/berthing_safe -j 2
format: flexmb-study
version: 1
scenario: ../scenarios/berthing_fast.yaml
set: {t_final: 260}
optimize:
  parameter: mission.plan.duration
  find: smallest
  range: [10, 200]
  tolerance: 0.5
  constraints:
    - {metric: residual_tip_deflection_m.tip2_y, max: 0.001}
    - {metric: residual_tip_deflection_m.tip11_y, max: 0.02}
