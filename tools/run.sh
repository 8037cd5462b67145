#!/usr/bin/env bash
# Main job: set up, build (Release), and run a paper scenario writing CSV.
#   tools/run.sh [SCENARIO] [OUT.csv]      default: models/scenarios/V2.yaml -> out/V2.csv
# The build directory is configured only when it has no CMakeCache.txt (reconfigure by hand:
# cmake -S . -B build ...); BUILD=dir selects another build directory.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-debian.sh
build=${BUILD:-build}
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
fi
cmake --build "$build" -j2
scen=${1:-models/scenarios/V2.yaml}
out=${2:-out/$(basename "${scen%.yaml}").csv}
mkdir -p "$(dirname "$out")"
"$build/flexmb" run "$scen" -o "$out"
