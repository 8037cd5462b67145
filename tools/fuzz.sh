#!/usr/bin/env bash
# Fuzz the file readers with libFuzzer (tests/fuzz): builds the harnesses with clang
# (-DFLEXMB_FUZZ=ON: ASan, UBSan with float-cast-overflow, libFuzzer's coverage) in build-fuzz,
# then runs each for SECONDS (default 30), two at a time, from seed corpora made of the
# shipped files, with a dictionary of the format's keys:
#   model     fmb_model_load              model files (spec and compile)
#   scenario  fmb_scenario_load           scenario files, and fmb_mission_load on a mission:
#   capture   fmb_capture_scenario_load   capture scenarios
#   modal     fmb_modal_load              modal data files (fast and document paths agree)
#   trace     fmb_trace_load              CSV traces (flexmb compare)
#   table     fmb_scenario_load           the CSV table of a tabulated scenario input
#   urdf      fmb_model_load              URDF files, mounted on B0 by a fixed model file
#   structure fe_structure_read           structure files (reading only: nothing is meshed;
#                                         built when flexmb_fe has Gmsh)
#   study     fmb_study_load              study files (grid, zip, random, optimize expanded)
# A hang longer than 10 s, a crash, a leak, a sanitizer report, more than 2 GB of memory or a
# reader failing without a located error (tests/fuzz/fuzz_common.h) fails the fuzzer; the input
# is kept in build-fuzz/fuzz/artifacts/NAME/, and tools/fuzz.sh exits 1. Each reproduces with
#   build-fuzz/tests/fuzz/fuzz_NAME FILE
# and becomes a regression test: tests/data/fuzz/ and tests/fuzz/test_fuzz_regressions.c.
# The corpora grow in build-fuzz/fuzz/corpus/NAME/ from one run to the next.
# Usage: tools/fuzz.sh [SECONDS]
# Environment: CC (default clang); FUZZ_BUILD, the build directory (default build-fuzz);
# FUZZ_JOBS, fuzzers run at a time (default 2); FUZZ_ONLY, the names of the fuzzers to run
# (default all); FUZZ_FLAGS, more libFuzzer flags (e.g. -use_value_profile=1).
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-30}
jobs=${FUZZ_JOBS:-2}
build=${FUZZ_BUILD:-build-fuzz}
t0=$(date +%s)
cmake -S . -B $build -DCMAKE_C_COMPILER="${CC:-clang}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DFLEXMB_FUZZ=ON -DFLEXMB_BUILD_TESTS=OFF \
  -DFLEXMB_WERROR=ON > /dev/null
cmake --build $build -j2 --target fuzzers > /dev/null
t1=$(date +%s)

out=$build/fuzz
rm -rf "$out/seeds" "$out/logs" "$out/artifacts"
mkdir -p "$out/seeds" "$out/logs" "$out/corpus"
# The work trees of the harnesses (tests/fuzz/fuzz_common.h) go to memory when it can.
shm=/dev/shm
[ -d $shm ] && [ -w $shm ] || shm=${TMPDIR:-/tmp}
tmp=$(mktemp -d "$shm/flexmb-fuzz.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# seed NAME FILE...: the seed corpus of a fuzzer (also the regression inputs found before)
seed() {
  local name=$1 f
  shift
  mkdir -p "$out/seeds/$name" "$out/corpus/$name" "$out/artifacts/$name"
  for f in "$@"; do
    [ -f "$f" ] && cp "$f" "$out/seeds/$name/"
  done
  return 0
}
shopt -s nullglob
# (tests/data/fuzz/NAME-*: the inputs found before; yaml-*: any YAML reader's; mission-*: the
# scenario harness's, which reads the mission: section too)
seed model models/*.yaml tests/data/model_*.yaml tests/data/fuzz/model-* tests/data/fuzz/yaml-*
seed scenario models/scenarios/[!c]*.yaml models/scenarios/circle*.yaml tests/data/scen_*.yaml \
  tests/data/mission_*.yaml tests/data/fuzz/scenario-* tests/data/fuzz/mission-* \
  tests/data/fuzz/yaml-*
seed capture models/scenarios/capture.yaml tests/data/fuzz/capture-* tests/data/fuzz/yaml-*
seed modal tests/fuzz/models/wings/*.yaml tests/data/modal_*.yaml tests/data/fuzz/modal-* \
  tests/data/fuzz/yaml-*
seed trace tests/data/*.csv tests/data/fuzz/trace-*
seed table tests/data/*.csv tests/data/fuzz/table-*
for r in tests/ref/*.csv; do # the reference traces, trimmed to their first rows
  head -n 12 "$r" > "$out/seeds/trace/$(basename "$r")"
done
seed urdf tests/data/urdf/*.urdf tests/data/urdf/real/*.urdf tests/data/fuzz/urdf-*
printf 't,tau\n0,0\n0.5,1e3\n1,-2.5\n' > "$out/seeds/table/tau_min.csv"
seed structure models/structures/*.yaml tests/data/fuzz/structure-*
sed -e 's/^geo: .*/msh: solar_array.msh/' -e '/^mesh_size:/d' models/structures/solar_array.yaml \
  > "$out/seeds/structure/solar_array_msh.yaml"
seed study models/studies/*.yaml tests/data/fuzz/study-*
printf 'format: flexmb-study\nversion: 1\nscenario: ../scenarios/berthing_fast.yaml\nkeep: csv\nzip:\n  mission.plan.duration: [10, 20]\n  t_final: [30, 40]\n' \
  > "$out/seeds/study/zip.yaml"
printf 'format: flexmb-study\nversion: 1\nscenario: ../scenarios/berthing_fast.yaml\nrandom:\n  samples: 4\n  seed: 7\n  params:\n    mission.plan.duration: {normal: [20, 2]}\n' \
  > "$out/seeds/study/random.yaml"

# run NAME DICT MAX_LEN: one fuzzer, its log in $out/logs/NAME.log, its exit code in .rc
run() {
  local name=$1 dict=$2 max_len=$3 rc=0
  TMPDIR=$tmp ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/tests/fuzz/fuzz_$name" "$out/corpus/$name" "$out/seeds/$name" \
    -dict="tests/fuzz/$dict.dict" -max_len="$max_len" -max_total_time="$secs" -timeout=10 \
    -rss_limit_mb=2048 -detect_leaks=1 -print_final_stats=1 \
    -artifact_prefix="$out/artifacts/$name/" ${FUZZ_FLAGS:-} > "$out/logs/$name.log" 2>&1 || rc=$?
  echo $rc > "$out/logs/$name.rc"
}
fuzzers="model:model:8192 scenario:scenario:8192 capture:capture:8192 modal:modal:16384
  trace:csv:4096 table:csv:4096 urdf:urdf:32768 structure:structure:8192 study:study:8192"
built=""
for f in $fuzzers; do # the structure fuzzer exists when flexmb_fe is built with Gmsh
  if [ -x "$build/tests/fuzz/fuzz_${f%%:*}" ]; then
    built="$built $f"
  else
    echo "fuzz: $build/tests/fuzz/fuzz_${f%%:*} is not built (no Gmsh): skipped" >&2
  fi
done
fuzzers=$built
if [ -n "${FUZZ_ONLY:-}" ]; then
  chosen=""
  for f in $fuzzers; do
    case " $FUZZ_ONLY " in *" ${f%%:*} "*) chosen="$chosen $f" ;; esac
  done
  fuzzers=$chosen
fi
running=0
for f in $fuzzers; do
  IFS=: read -r name dict max_len <<< "$f"
  run "$name" "$dict" "$max_len" &
  running=$((running + 1))
  if [ $running -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true
t2=$(date +%s)

# The summary: per fuzzer the executions, exec/s and coverage (libFuzzer's cov: and ft:).
fail=0
printf '%-9s %-7s %10s %8s %6s %7s %7s\n' fuzzer result execs exec/s cov ft corpus
for f in $fuzzers; do
  name=${f%%:*}
  log=$out/logs/$name.log
  rc=$(cat "$out/logs/$name.rc")
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  corp=$(grep -o 'corp: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  result=ok
  if [ "$rc" != 0 ] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|^fuzz: |Test unit written' "$log"; then
    result=FAILED
    fail=1
  fi
  printf '%-9s %-7s %10s %8s %6s %7s %7s\n' "$name" $result "${execs:-?}" "${rate:-?}" \
    "${cov:-?}" "${ft:-?}" "${corp:-?}"
done
echo "build $((t1 - t0)) s, fuzzing $((t2 - t1)) s ($secs s per fuzzer, $jobs at a time)"
if [ $fail -ne 0 ]; then
  for f in $fuzzers; do
    name=${f%%:*}
    log=$out/logs/$name.log
    if [ "$(cat "$out/logs/$name.rc")" != 0 ] ||
      grep -qE 'ERROR: |runtime error:|^fuzz: |Test unit written' "$log"; then
      echo "---- $name ($log)"
      grep -E -A30 'ERROR: |runtime error:|^fuzz: |ALARM|Test unit written' "$log" | head -60
      ls "$out/artifacts/$name/" 2>/dev/null | sed "s|^|  input: $out/artifacts/$name/|"
    fi
  done
  exit 1
fi
