#!/bin/sh
# The cost of flexmb sweep: the overhead per case (worker process, loading the files, the
# summary) against the case's own run time (wall_s of its summary), and the cases per second
# of -j 2 and mpirun -np 2 against -j 1. By default 24 berthing_fast cases (cubic and
# quintic, 27-38 s movements, 60 s each: the shortest berthing runs, where the overhead
# weighs most); or any study file (e.g. models/studies/berthing_time.yaml). On a machine
# others use, the figures are noisy.
#   tools/bench_sweep.sh [BUILD_DIR [STUDY.yaml]]
set -eu
F=$(cd "${1:-build}" && pwd)/flexmb
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d "${TMPDIR:-/tmp}/flexmb_bench_sweep.XXXXXX")
trap 'rm -rf "$T"' EXIT
if [ -n "${2:-}" ]; then
  STUDY=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
else
  STUDY=$T/study.yaml
  cat >"$STUDY" <<EOS
format: flexmb-study
version: 1
scenario: $SRC/models/scenarios/berthing_fast.yaml
grid:
  mission.plan.profile: [cubic, quintic]
  mission.plan.duration: [27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38]
EOS
fi
now() { date +%s.%N; }
timed() { # output dir, command before "sweep"..., then the options after -- 
  out=$1
  shift
  t0=$(now)
  "$@" >/dev/null 2>&1 || true
  echo "$(now) - $t0" | bc -l
}
t1=$(timed j1 "$F" sweep "$STUDY" -o "$T/j1" -q -j 1)
t2=$(timed j2 "$F" sweep "$STUDY" -o "$T/j2" -q -j 2)
# the cases' own run time: the mean of the wall_s column
N=$(($(wc -l <"$T/j1/summary.csv") - 1))
col=$(head -1 "$T/j1/summary.csv" | tr , '\n' | grep -nx wall_s | cut -d: -f1)
run=$(tail -n +2 "$T/j1/summary.csv" | cut -d, -f"$col" | awk '{s += $1} END {print s / NR}')
over=$(echo "$t1 / $N - $run" | bc -l)
printf 'case run time (wall_s, mean of %d): %.3f s\n' "$N" "$run"
printf -- '-j 1: %.2f s for %d cases: %.3f s per case, overhead %.4f s per case = %.2f %% of the run time\n' \
  "$t1" "$N" "$(echo "$t1 / $N" | bc -l)" "$over" "$(echo "100 * $over / $run" | bc -l)"
printf -- '-j 2: %.2f s: speedup %.2fx\n' "$t2" "$(echo "$t1 / $t2" | bc -l)"
if command -v mpirun >/dev/null 2>&1; then
  tm=$(timed mpi env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    mpirun --oversubscribe -np 2 "$F" sweep "$STUDY" -o "$T/mpi" -q)
  printf 'mpirun -np 2: %.2f s: speedup %.2fx\n' "$tm" "$(echo "$t1 / $tm" | bc -l)"
fi
# What the machine itself gives: the same berthing case run twice one after the other and
# twice at once, no sweep involved. The sweep's -j 2 speedup cannot exceed this ratio (on a
# virtual machine whose two cores share their hardware it is well below 2).
S="$SRC/models/scenarios/berthing_fast.yaml"
t0=$(now)
"$F" run "$S" --no-output -q
"$F" run "$S" --no-output -q
ts=$(echo "$(now) - $t0" | bc -l)
t0=$(now)
"$F" run "$S" --no-output -q &
"$F" run "$S" --no-output -q
wait
tp=$(echo "$(now) - $t0" | bc -l)
printf 'two independent runs, in turn %.2f s, at once %.2f s: the machine'"'"'s own speedup %.2fx\n' \
  "$ts" "$tp" "$(echo "$ts / $tp" | bc -l)"
