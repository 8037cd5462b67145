#!/bin/sh
# The own-spacecraft example (models/examples, docs/own_spacecraft.md) stays a healthy run:
# the mission scenario to 2 s and the rigid-panel scenario with joint torques to 1 s complete
# with no health warning, no joint beyond its limits or effort, and, free-floating with
# internal forces only, the momentum and angular momentum of every CSV row equal to the first
# row's to 1e-9 (kg m/s, kg m^2/s; the system's momenta are about 1 to 10, so 1e-9 is 1e-10 of
# their scale and far above the integrator's 1e-12). The bus must react (turn by more than
# 0.005 rad) and the panels vibrate (tip deflection above 0.01 mm) in the mission, and so in
# the mission with the shipped solar arrays (own_spacecraft_array.yaml).
#   tests/examples/test_own_spacecraft.sh FLEXMB SOURCE_DIR
set -u
F=$1
E=$2/models/examples/scenarios
T=$(mktemp -d "${TMPDIR:-/tmp}/flexmb_own_sc.XXXXXX")
trap 'rm -rf "$T"' EXIT
fail=0
no() { echo "FAIL: $*"; fail=1; }
# max over rows of |column - its first row value|, and max |column| over rows
col_stats() { # csv, column -> "maxdev maxabs"
  awk -F, -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i; next }
    { v = $k + 0; if (NR == 2) v0 = v; d = v - v0; d = d < 0 ? -d : d; a = v < 0 ? -v : v
      if (d > dm) dm = d; if (a > am) am = a }
    END { if (!k) print "missing"; else printf "%.17g %.17g\n", dm, am }' "$1"
}
check_run() { # name, scenario, run options...
  name=$1 scen=$2
  shift 2
  "$F" run "$scen" -o "$T/$name.csv" -q "$@" 2> "$T/$name.err"
  rc=$?
  [ $rc = 0 ] || { no "$name: exit $rc"; cat "$T/$name.err"; return; }
  J=$T/$name.summary.json
  grep -q '"completed": true' "$J" || no "$name: not completed"
  nw=0 && [ -n "${VEL:-}" ] && nw=1 # the velocity limit's warning
  grep -q "\"warnings\": $nw," "$J" || no "$name: health warnings: $(grep -o '"first_warning": [^}]*' "$J")"
  # VEL: the one joint expected beyond its velocity limit (the rigid scenario's open-loop torques)
  if [ -n "${VEL:-}" ]; then
    grep -q "\"joint_limits\": \[{\"joint\": \"$VEL\", [^]{]*\"kind\": \"velocity\"}\]" "$J" ||
      no "$name: not $VEL alone beyond its velocity limit: $(grep joint_limits "$J")"
  else
    grep -q '"joint_limits": \[\]' "$J" || no "$name: a joint left its limits"
  fi
  grep -q '"effort_exceeded": \[\]' "$J" || no "$name: a joint exceeded its effort"
  grep -q '"momentum_checked": true' "$J" || no "$name: momentum not checked (not free-floating?)"
  # stderr with -q: only the URDF's read-past note
  if grep -v "elements without dynamics ignored" "$T/$name.err" |
    grep -v "joint ${VEL:-} exceeded its velocity limit" | grep -q .; then
    no "$name: unexpected messages:"; cat "$T/$name.err"
  fi
  for c in momentum_x momentum_y momentum_z angmom_x angmom_y angmom_z; do
    set -- $(col_stats "$T/$name.csv" $c)
    [ "$1" != missing ] || { no "$name: no column $c"; continue; }
    awk -v d="$1" 'BEGIN { exit !(d <= 1e-9) }' || no "$name: $c drifts by $1 (at most 1e-9)"
  done
  echo "ok: $name ($(grep -o '"momentum_drift": [^,]*' "$J"), $(grep -o '"angular_momentum_drift": [^,]*' "$J"))"
}
check_run mission "$E/own_spacecraft.yaml" --set t_final=2
set -- $(col_stats "$T/mission.csv" bus_pitch)
awk -v a="$2" 'BEGIN { exit !(a > 0.005) }' || no "mission: the bus does not react (max |pitch| $2 rad)"
for c in tipPANEL_L_y tipPANEL_R_y; do
  set -- $(col_stats "$T/mission.csv" $c)
  awk -v a="$2" 'BEGIN { exit !(a > 1e-5) }' || no "mission: $c does not vibrate (max $2 m)"
done
check_run array "$E/own_spacecraft_array.yaml" --set t_final=2
set -- $(col_stats "$T/array.csv" bus_roll)
awk -v a="$2" 'BEGIN { exit !(a > 0.005) }' || no "array: the bus does not react (max |roll| $2 rad)"
for c in tipARRAY_L_y tipARRAY_R_y; do
  set -- $(col_stats "$T/array.csv" $c)
  awk -v a="$2" 'BEGIN { exit !(a > 1e-5) }' || no "array: $c does not vibrate (max $2 m)"
done
# its constant torques drive the KUKA's joint 4 past its rated 1.309 rad/s (URDF velocity), the
# first CSV row beyond is the summary's first_time
VEL=iiwa_joint_4 check_run rigid "$E/own_spacecraft_rigid.yaml" --t-final 1
t1=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "diiwa_joint_4") k = i; next }
  { x = $k < 0 ? -$k : $k; if (x > 1.3089969389957472) { printf "%.10g", $1; exit } }' "$T/rigid.csv")
grep -q "\"joint_limits\": \[{\"joint\": \"iiwa_joint_4\", \"first_time\": $t1," "$T/rigid.summary.json" ||
  no "rigid: first time beyond the velocity limit not the CSV's $t1: $(grep joint_limits "$T/rigid.summary.json")"
set -- $(col_stats "$T/rigid.csv" angmom_z)
awk -v a="$2" 'BEGIN { exit !(a > 0.1) }' || no "rigid: the tumbling bus has no angular momentum ($2)"
exit $fail
