#!/bin/sh
# Regenerate the shipped solar-wing modal data files (spec conventions §4) with the
# project's own FE tool:
#   models/wings/robot_wing.fmbmodal.yaml   wings B2/B3 (B3 via the model file's mirror: z)
#   models/wings/target_wing.fmbmodal.yaml  wings B11/B12 (B12 via mirror: z)
# and the same plates with 10 modes (*_10modes.fmbmodal.yaml: the post-impact system with
# 10 modes per wing, models/post_impact_flex_10modes.yaml, used by `flexmb bench`), and the
# solar panel of the own-spacecraft example (docs/own_spacecraft.md):
#   models/examples/wings/panel.fmbmodal.yaml  (run from models/examples, 0.5 % damping)
# Plates of Table 2 clamped along the whole root edge, floating frame at the hinge (root
# edge centre), 5 (10) modes, zero damping. Each file records its command in `generator`.
# The shipped files were made by the plate tool's own rectangle element, before the plate became
# a structure on the shared shell elements; this script, run with today's tool, gives them again
# to the rounding floor of their modes, not bit for bit (docs/fe_modal.md §2: up to 1.5e-7 in
# the target wing's first frequency, 9e-10 in a shape), which tests/fe/test_fe_wings.c
# measures and checks. Commit a regeneration only with a change of the model itself: the
# shipped scenarios' results follow the files' bits.
# Usage: tools/gen_wing_modes.sh [path/to/flexmb]   (default: build/flexmb)
# or:    cmake --build build --target wing_modes
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
flexmb=${1:-$root/build/flexmb}
case $flexmb in
/*) ;;
*) flexmb=$(pwd)/$flexmb ;;
esac
cd "$root"
mkdir -p models/wings
# The commands below are recorded verbatim in the files (run from the repository root).
"$flexmb" modal --length 8.88 --width 2.33 --thickness 0.025 --density 30 --youngs 8e9 \
  --poisson 0.3 --mesh 16x64 --bc root-clamped --modes 5 --damping 0 --hinge 0,0,0 \
  -o models/wings/robot_wing.fmbmodal.yaml
"$flexmb" modal --length 16.262 --width 2.29 --thickness 0.025 --density 30 --youngs 8e9 \
  --poisson 0.3 --mesh 16x112 --bc root-clamped --modes 5 --damping 0 --hinge 0,0,0 \
  -o models/wings/target_wing.fmbmodal.yaml
"$flexmb" modal --length 8.88 --width 2.33 --thickness 0.025 --density 30 --youngs 8e9 \
  --poisson 0.3 --mesh 16x64 --bc root-clamped --modes 10 --damping 0 --hinge 0,0,0 \
  -o models/wings/robot_wing_10modes.fmbmodal.yaml
"$flexmb" modal --length 16.262 --width 2.29 --thickness 0.025 --density 30 --youngs 8e9 \
  --poisson 0.3 --mesh 16x112 --bc root-clamped --modes 10 --damping 0 --hinge 0,0,0 \
  -o models/wings/target_wing_10modes.fmbmodal.yaml
# the example's panel, with the tutorial's command as it is typed in models/examples
(cd models/examples && mkdir -p wings && "$flexmb" modal --length 6 --width 2 --thickness 0.02 \
  --density 120 --youngs 30e9 --mesh 8x24 --modes 4 --damping 0.005 -o wings/panel.fmbmodal.yaml)
