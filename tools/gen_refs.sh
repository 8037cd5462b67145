#!/usr/bin/env bash
# Regenerates the reference traces tests/ref/V1.csv, V2.csv, V3.csv (docs/verification.md).
#
# Route: SUNDIALS CVODE, variable-order BDF with Newton iteration and a dense LU, at
# rtol 1e-13, atol 1e-15 -- independent of the Gill path (eq. 110-111) except for the
# right-hand side fmb_forward itself. Output every 0.01 s by CVODE's dense output,
# subsampled to every 0.05 s (--every 5: 401 rows) and reduced to the columns the
# verification compares (t, every generalized coordinate, tip deflections, end-effector
# pose, total energy) to keep the files small.
# rtol 1e-13 is 100 times tighter than the 1e-11 first asked for, on measurement: on V2, CVODE
# at 1e-11 differs from 1e-13 by 1e-8 rad (joint angles), within a factor 3 of Gill's error
# at dt = 0.005 that the regression test measures, and at 1e-12 by 5e-11 rad in the base
# attitude, the size of Gill's dt = 0.005 error there. At 1e-13, BDF and Adams agree to
# 1.6e-8 rad on V1 (joint 7 spins up to 517 rad), 6.5e-11 rad on V2, 3.7e-11 rad on V3,
# 30 to 600 times below Gill's dt = 0.005 error (docs/verification.md).
#
# usage: tools/gen_refs.sh [BUILD_DIR]   (default build-verify; builds it if needed)
# The exact command for each file is also written into the file's '#' header lines.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-verify}
if [ ! -x "$build/flexmb" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" -j2 > /dev/null
fi
mkdir -p tests/ref
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for v in V1 V2 V3; do
  cmd="flexmb run models/scenarios/$v.yaml -o $v.full.csv --integrator cvode-bdf --rtol 1e-13 --atol 1e-15 --dt 0.01 --every 5"
  "$build/flexmb" run "models/scenarios/$v.yaml" -o "$tmp/$v.full.csv" --integrator cvode-bdf \
    --rtol 1e-13 --atol 1e-15 --dt 0.01 --every 5 2> "$tmp/$v.log"
  stats=$(grep 'integrator' "$tmp/$v.log" | sed 's/^flexmb: //')
  {
    echo "# flexmb reference trace $v (tools/gen_refs.sh; docs/verification.md)"
    echo "# command: $cmd"
    echo "# then the columns t, coordinates, tip*_y, ee_*, energy_total are kept"
    echo "# $stats"
    echo "# flexmb $("$build/flexmb" --version | cut -d' ' -f2), SUNDIALS $(dpkg-query -W -f='${Version}' libsundials-dev 2>/dev/null || echo '?')"
    awk -F, 'NR == 1 {
               for (i = 1; i <= NF; i++)
                 if ($i !~ /^(d|tau_|momentum_|angmom_|energy_kinetic|energy_elastic|work_)/)
                   keep[++n] = i
             }
             { line = $keep[1]; for (k = 2; k <= n; k++) line = line "," $keep[k]; print line }' \
      "$tmp/$v.full.csv"
  } > "tests/ref/$v.csv"
  echo "tests/ref/$v.csv: $(grep -vc '^#' "tests/ref/$v.csv") lines; $stats"
done
