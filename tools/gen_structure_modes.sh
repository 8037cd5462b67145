#!/bin/sh
# Regenerate the shipped structure modal files (docs/fe_modal.md §11) bit for bit:
#   models/structures/solar_array.fmbmodal.yaml  the deployable solar array (yoke + three
#                                                panels), from models/structures/solar_array.yaml
# Usage: tools/gen_structure_modes.sh [path/to/flexmb]   (default: build/flexmb)
# or:    cmake --build build --target structure_modes
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
flexmb=${1:-$root/build/flexmb}
case $flexmb in
/*) ;;
*) flexmb=$(pwd)/$flexmb ;;
esac
cd "$root"
# The command below is recorded verbatim in the file (run from the repository root).
"$flexmb" modal models/structures/solar_array.yaml -o models/structures/solar_array.fmbmodal.yaml
