# output_every: 1e300 was converted to int (UBSan float-cast-overflow, capture_file.c)
format: flexmb-capture
version: 1
model: ../capture_scene.yaml
t_final: 1
dt: 0.01
output_every: 1e300
