format: flexmb-scenario
version: 1
model: ../../models/post_impact_rigid.yaml
t_final: 1
dt: 0.01
mission:
  plan:
    type: circle
    duration: 1
    center: [4.7, 3.95, 1.0]
    task_body: B77
