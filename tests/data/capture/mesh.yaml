# The palm's collision shape is a mesh: refused.
format: flexmb-capture
version: 1
model: scene_mesh.yaml
geometry:
  - {name: grip, body: palm, from_model: true}
  - {name: tgt, body: target, shape: box, half: [0.1, 0.1, 0.1]}
t_final: 2
dt: 0.005
gripper:                        # 2 mm below the fingertip sphere's top
  body: palm
  pos: [0, 0, 0.3405]
  rot: E
target:
  body: target
  grasp: {pos: [0, 0, -0.1], rot: E}   # the middle of the box's bottom face
  start: {offset: [0.004, -0.003, 0.05]}
  velocity: [0, 0, -0.05]
capture:
  box: [0.01, 0.01, 0.001]         # the fingertip 1 to 3 mm into the box
contact:
  pairs: [[grip_0, tgt], [grip_1, tgt], [grip_2, tgt]]
  law: spring_damper
  stiffness: 10000
  damping: 50
  friction: 0.1
  slip_velocity: 0.001
clearance: {a: [palm], b: [target], warn_distance: 0.001}
