# from_model.yaml with the palm's shapes written out from gripper.urdf.
format: flexmb-capture
version: 1
model: scene.yaml
geometry:
  - {name: grip_0, body: palm, shape: box, half: [0.1, 0.1, 0.025], pos: [0, 0, 0.025]}
  - {name: grip_1, body: palm, shape: cylinder, radius: 0.02, length: 0.25, pos: [0, 0, 0.125],
     rot: [1, 0, 0, 0, 6.123233995736766e-17, -1, 0, 1, 6.123233995736766e-17]}   # roll 90 deg
  - {name: grip_2, body: palm, shape: sphere, radius: 0.03, pos: [0, 0, 0.3125]}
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
