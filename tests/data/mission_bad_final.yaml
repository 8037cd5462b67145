format: flexmb-scenario
version: 1
model: ../../models/post_impact_rigid.yaml
t_final: 1
dt: 0.01
mission:
  plan:
    type: joint
    duration: 1
    final_deg: [90, 90, -80]
