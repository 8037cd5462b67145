# Deployable solar array: yoke + three panels, panel hinges as rotational springs about the
# hinge axis (x), hinge hardware as point masses (docs/fe_modal.md §11). Clamped at the root
# hinge (the spacecraft side); the modal file is written by
#   cmake --build build --target structure_modes   (tools/gen_structure_modes.sh)
format: flexmb-structure
version: 1
geo: solar_array.geo
mesh_size: 0.1
recombine: true
materials:
  cfrp: {youngs: 1.2e11, poisson: 0.3, density: 1600}          # yoke tubes
  honeycomb: {youngs: 8e9, poisson: 0.3, density: 30}          # panels (smeared sandwich)
groups:
  root: {hinge: true}               # the root hinge: floating-frame origin, clamped
  yoke: {beam: {material: cfrp, orientation: [0, 1, 0], tube: {outer_diameter: 0.05, wall: 0.002}}}
  panels: {shell: {thickness: 0.025, material: honeycomb}}
  # panel edges tied rigidly to their hinge points
  p1_start: {rigid: {to: h1_panel}}
  p1_end: {rigid: {to: h2_p1}}
  p2_start: {rigid: {to: h2_p2}}
  p2_end: {rigid: {to: h3_p2}}
  p3_start: {rigid: {to: h3_p3}}
  # hinges: deployed and latched, 500 N m/rad about the hinge axis; stiff otherwise
  h1_panel: {spring: {to: h1_yoke, rotational: [500, 1e6, 1e6], translational: [1e8, 1e8, 1e8], axis: [1, 0, 0]},
             mass: {mass: 0.4, inertia: [2e-4, 2e-4, 2e-4]}}
  h2_p2: {spring: {to: h2_p1, rotational: [500, 1e6, 1e6], translational: [1e8, 1e8, 1e8], axis: [1, 0, 0]},
          mass: {mass: 0.4, inertia: [2e-4, 2e-4, 2e-4]}}
  h3_p3: {spring: {to: h3_p2, rotational: [500, 1e6, 1e6], translational: [1e8, 1e8, 1e8], axis: [1, 0, 0]},
          mass: {mass: 0.4, inertia: [2e-4, 2e-4, 2e-4]}}
  h1_yoke: {mass: {mass: 0.6, inertia: [5e-4, 5e-4, 5e-4]}}   # yoke-side hinge bracket
  h2_p1: {attach: true}
  h3_p2: {attach: true}
  tip: {tip: true}
modes: 8
damping: 0
