#!/usr/bin/env bash
# Instruction counts (valgrind --tool=callgrind) per forward-dynamics evaluation and per Gill
# step, per pipeline stage, for the articulated (default), composite and reference paths of flexmb:
# a machine-independent, repeatable complement to `flexmb bench` (docs/performance.md).
#
# usage: tools/callgrind_count.sh [-B BUILD_DIR] [-n N] [--json] [SCENARIO.yaml...]
#   -B DIR  build directory (default: build-callgrind, configured Release if missing; an
#           existing one, e.g. build, gets its flexmb_perf_driver target (re)built)
#   -n N    forward evaluations per count (default 400; N/4 Gill steps)
#   SCENARIO default: models/scenarios/V2.yaml and V3.yaml
#
# Method: flexmb_perf_driver (tools/perf_driver.c) runs N evaluations (or N/4 steps) at the
# scenario's initial state, under callgrind, and once with 0; the inclusive instruction
# counts of each function (callgrind_annotate --inclusive=yes) are differenced, so loading
# and compiling the model cancel, and divided by the number of calls. LD_BIND_NOW=1 keeps
# the lazy symbol binding out of the first call. The counts depend only on the binary and
# the inputs, not on the load of the machine.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-callgrind"
n=400
json=0
scen=()
while [ $# -gt 0 ]; do
  case "$1" in
    -B) build="$(realpath -m "$2")"; shift 2 ;;
    -n) n="$2"; shift 2 ;;
    --json) json=1; shift ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "callgrind_count.sh: unknown option $1" >&2; exit 2 ;;
    *) scen+=("$(realpath "$1")"); shift ;;
  esac
done
[ ${#scen[@]} -gt 0 ] || scen=("$root/models/scenarios/V2.yaml" "$root/models/scenarios/V3.yaml")
command -v valgrind >/dev/null && command -v callgrind_annotate >/dev/null || {
  echo "callgrind_count.sh: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target flexmb_perf_driver -j2 >/dev/null
drv="$build/flexmb_perf_driver"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

funcs="fmb_forward fmb_step fmbi_stage_kinematics fmb_scenario_inputs fmbi_stage_body_terms
fmbi_stage_assemble_composite fmbi_stage_assemble fmbi_stage_articulated fmbi_tree_ldl_solve
fmb_solve_gauss"

# inclusive Ir per function: "name count" lines
count() { # scenario path mode reps out
  LD_BIND_NOW=1 valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$drv" "$1" "$2" "$3" "$4" \
    >/dev/null 2>"$tmp/vg.log" || { cat "$tmp/vg.log" >&2; exit 3; }
  callgrind_annotate --inclusive=yes --threshold=100 "$tmp/cg" 2>/dev/null |
    awk 'match($0, /^ *[0-9,]+ +\( *[0-9.]+%\) +/) {
           c = $1; gsub(/,/, "", c); rest = substr($0, RLENGTH + 1); split(rest, w, " ")
           f = w[1]; sub(/^.*:/, "", f); if (!(f in s)) s[f] = c }
         END { for (f in s) print f, s[f] }' >"$5"
}
# per-call difference of function f between two count files
per() { # file_n file_0 func calls
  awk -v f="$3" -v c="$4" 'FNR == NR { if ($1 == f) a = $2; next }
    $1 == f { b = $2 } END { printf "%.0f", (a - b) / c }' "$1" "$2"
}

nstep=$(( n / 4 > 0 ? n / 4 : 1 ))
rows=()
for sc in "${scen[@]}"; do
  label="$(basename "$sc" .yaml)"
  count "$sc" articulated forward 0 "$tmp/f_0" # baseline: load, compile, create; no evaluation
  cp "$tmp/f_0" "$tmp/s_0"
  for path in articulated composite reference; do
    count "$sc" "$path" forward "$n" "$tmp/f_n"
    count "$sc" "$path" step "$nstep" "$tmp/s_n"
    fwd=$(per "$tmp/f_n" "$tmp/f_0" fmb_forward "$n")
    kin=$(per "$tmp/f_n" "$tmp/f_0" fmbi_stage_kinematics "$n")
    inp=$(per "$tmp/f_n" "$tmp/f_0" fmb_scenario_inputs "$n")
    body=$(per "$tmp/f_n" "$tmp/f_0" fmbi_stage_body_terms "$n")
    asmc=$(per "$tmp/f_n" "$tmp/f_0" fmbi_stage_assemble_composite "$n")
    asmj=$(per "$tmp/f_n" "$tmp/f_0" fmbi_stage_assemble "$n")
    aba=$(per "$tmp/f_n" "$tmp/f_0" fmbi_stage_articulated "$n")
    tree=$(per "$tmp/f_n" "$tmp/f_0" fmbi_tree_ldl_solve "$n")
    gauss=$(per "$tmp/f_n" "$tmp/f_0" fmb_solve_gauss "$n")
    step=$(per "$tmp/s_n" "$tmp/s_0" fmb_step "$nstep")
    asm=$(( asmc + asmj ))
    solve=$(( tree + gauss ))
    other=$(( fwd - kin - inp - body - asm - aba - solve ))
    rows+=("$label $path $fwd $kin $inp $body $asm $aba $solve $other $step")
  done
done

if [ "$json" -eq 1 ]; then
  printf '{"n_forward": %d, "n_step": %d, "counts": [' "$n" "$nstep"
  sep=""
  for r in "${rows[@]}"; do
    set -- $r
    printf '%s\n {"scenario": "%s", "path": "%s", "forward": %s, "kinematics": %s, "inputs": %s, "body_terms": %s, "assembly": %s, "articulated": %s, "solve": %s, "other": %s, "gill_step": %s}' \
      "$sep" "$1" "$2" "$3" "$4" "$5" "$6" "$7" "$8" "$9" "${10}" "${11}"
    sep=","
  done
  printf ']}\n'
else
  echo "instructions (Ir) per forward evaluation and per Gill step at the initial state;"
  echo "valgrind $(valgrind --version | sed 's/valgrind-//'), $n evaluations, $nstep steps, binary $drv"
  printf '%-8s %-12s %9s %9s %7s %9s %9s %11s %9s %7s %10s\n' scenario path forward \
    kinematics inputs body_terms assembly articulated solve other gill_step
  for r in "${rows[@]}"; do
    set -- $r
    printf '%-8s %-12s %9s %9s %7s %9s %9s %11s %9s %7s %10s\n' "$@"
  done
  echo "assembly = fmbi_stage_assemble_composite (composite) or fmbi_stage_assemble (reference);"
  echo "solve = fmbi_tree_ldl_solve or fmb_solve_gauss; other = the rest of fmb_forward"
  echo "(state checks, power of the inputs, copies); inputs = the scenario's signals."
fi
