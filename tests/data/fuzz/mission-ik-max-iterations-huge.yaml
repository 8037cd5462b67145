# max_iterations: 1e300 was converted to int (UBSan float-cast-overflow, mission_file.c)
format: flexmb-scenario
version: 1
model: ../pre_impact_rigid.yaml
t_final: 1
dt: 0.01
mission:
  joints: [theta1, theta2, theta3, theta4, theta5, theta6, theta7]
  plan:
    type: circle
    duration: 1
    center: [4.7, 3.95, 1.0]
    radius: 1.0
    phi_start_deg: 360
    phi_end_deg: 0
    task_body: B10
    ik: {sample_dt: 0.05, max_iterations: 1e300}
