#!/bin/sh
# --set on each kind of path (scenario field, nested field, named input, model body by name, a
# list item) and its errors (a misspelt field, an unknown entry, an index out of range, a bad
# value), each named with the override.   tests/study/test_set.sh FLEXMB SOURCE_DIR
set -u
F=$1
S=$2/models/scenarios
T=$(mktemp -d "${TMPDIR:-/tmp}/flexmb_set_test.XXXXXX")
trap 'rm -rf "$T"' EXIT
fail=0
ok() { # name, expected exit, expected text in stderr or the summary, run arguments...
  name=$1 want=$2 text=$3
  shift 3
  "$F" run "$@" -q -o "$T/o.csv" 2>"$T/err.txt"
  got=$?
  if [ "$got" = "$want" ] && { grep -qF -- "$text" "$T/err.txt" || grep -qF -- "$text" "$T/o.summary.json"; }; then
    echo "ok: $name"
  else
    echo "FAIL: $name (exit $got, want $want; '$text' not found)"; cat "$T/err.txt"; fail=1
  fi
}
B="$S/berthing_fast.yaml --set t_final=0.5"
ok "scenario field" 0 '"t_final_s": 0.5' $B
ok "nested field, recorded" 0 '"mission.plan.duration": "20"' $B --set mission.plan.duration=20
ok "initial value" 0 '"initial.theta1_deg": "61"' $B --set initial.theta1_deg=61
ok "named input" 0 '"inputs.H4.sine.amplitude": "20"' "$S/V1.yaml" --set t_final=0.1 --set inputs.H4.sine.amplitude=20
ok "model body by name" 0 '"model.bodies.B1.mass": "1600"' $B --set model.bodies.B1.mass=1600
ok "list item" 0 '"t_final_s": 0.5' "$S/berthing_fast_table3.yaml" --set t_final=0.5 --set 'model.bodies.B2.flexible.frequencies_hz[0]=0.5'
ok "misspelt field" 2 "--set mission.plan.durration=40: mission.plan: unknown field 'durration' (did you mean 'duration'?" $B --set mission.plan.durration=40
ok "unknown body" 2 "no entry named 'B99' in this list (its names: B1, B2" $B --set model.bodies.B99.mass=3
ok "index out of range" 2 "'frequencies_hz' has 3 items (index 0 to 2): [7] is out of range" "$S/berthing_fast_table3.yaml" --set 'model.bodies.B2.flexible.frequencies_hz[7]=0.5'
ok "bad value, the reader's check" 2 "--set mission.plan.duration=-5: mission.plan: duration must be > 0, got -5" $B --set mission.plan.duration=-5
ok "bad value, the compiler's check" 2 "--set model.bodies.B1.mass=-3: B1: mass must be > 0" $B --set model.bodies.B1.mass=-3
ok "a value where fields are" 2 "'dt' is a plain scalar: it has no field 'x'" $B --set dt.x=1
ok "no =" 2 "--set: needs PATH=VALUE" $B --set dt
ok "set twice" 2 "'dt' is set twice" $B --set dt=0.01 --set dt=0.02
exit $fail
