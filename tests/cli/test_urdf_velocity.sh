#!/bin/sh
# A joint's velocity limit is reported like its position limits: a URDF joint's <limit
# velocity> (tests/data/urdf/vel_arm.urdf, one link driven by a constant torque past 0.5 rad/s)
# and a model file's limits.velocity (V1's H5). The summary's joint_limits entry has kind
# "velocity", the first time of the first CSV row whose rate exceeds the limit, the CSV's
# extreme rate and the limit as [-v, v]; stderr says so; --stop-at-limits stops there (exit 3,
# the .partial ends before that row); a limit not reached, or 0 (none), reports nothing;
# `flexmb info --json` gives the limit.
#   tests/cli/test_urdf_velocity.sh FLEXMB SOURCE_DIR
set -u
F=$1
S=$2
T=$(mktemp -d "${TMPDIR:-/tmp}/flexmb_urdfvel.XXXXXX")
trap 'rm -rf "$T"' EXIT
fail=0
no() { echo "FAIL: $*"; fail=1; }
cd "$T" || exit 1
# the first t with |column| > v, and the extreme |column|, signed: "t value"
first_beyond() { # csv column v
  awk -F, -v c="$2" -v v="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i; next }
    { x = $k + 0; a = x < 0 ? -x : x
      if (a > v && t1 == "") t1 = $1
      if (a > am) { am = a; xm = x } }
    END { if (!k) print "missing"; else printf "%s %.17g\n", t1, xm }' "$1"
}
# the joint_limits entry of a joint in a summary, as "first_time value lower upper kind"
entry() { # summary joint
  grep '"joint_limits"' "$1" | tr '{' '\n' | grep "\"joint\": \"$2\"" |
    sed 's/.*"first_time": \([^,]*\), "value": \([^,]*\), "lower": \([^,]*\), "upper": \([^,]*\), "kind": "\([a-z]*\)".*/\1 \2 \3 \4 \5/'
}
# close to 1e-9 relative (the summary's numbers have 10 digits)
close() { awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; d = d < 0 ? -d : d; s = b < 0 ? -b : b
  exit !(d <= 1e-9 * s + 1e-300) }'; }
check() { # name scenario column limit
  name=$1
  "$F" run "$2" -o "$name.csv" 2> "$name.err"
  rc=$?
  [ $rc = 0 ] || { no "$name: exit $rc"; cat "$name.err"; return; }
  set -- $(first_beyond "$name.csv" "$3" "$4") "$4" "$(entry "$name.summary.json" "$5")"
  t1=$1 xm=$2 v=$3
  shift 3
  set -- $*
  [ $# = 5 ] || { no "$name: no velocity entry in $(grep joint_limits "$name.summary.json")"; return; }
  [ "$5" = velocity ] || no "$name: kind $5"
  [ "$1" = "$t1" ] || no "$name: first_time $1, the CSV's first row beyond: $t1"
  close "$2" "$xm" || no "$name: value $2, the CSV's extreme rate $xm"
  [ "$3" = "-$v" ] && [ "$4" = "$v" ] || no "$name: limits $3 $4, not -$v $v"
  grep -q "exceeded its velocity limit $v at t = $t1 s" "$name.err" ||
    { no "$name: no stderr line"; cat "$name.err"; }
  "$F" run "$scen" -o "${name}_stop.csv" --stop-at-limits 2> "${name}_stop.err"
  rc=$?
  [ $rc = 3 ] || no "$name --stop-at-limits: exit $rc"
  grep -q "exceeded its velocity limit .*stopped by limits_stop" "${name}_stop.err" ||
    { no "$name --stop-at-limits: message"; cat "${name}_stop.err"; }
  last=$(tail -n 1 "${name}_stop.csv.partial" | cut -d, -f1)
  awk -v a="$last" -v b="$t1" 'BEGIN { exit !(a < b) }' || no "$name: .partial ends at $last"
}
quiet() { # name scenario: no velocity report
  "$F" run "$2" -o "$1.csv" -q 2> "$1.err" || no "$1: exit $?"
  grep -q '"joint_limits": \[\]' "$1.summary.json" || no "$1: $(grep joint_limits "$1.summary.json")"
  ! grep -q velocity "$1.err" || no "$1: $(cat "$1.err")"
}
model() { # urdf velocity -> m.yaml with the arm's limit set to it
  sed "s/velocity=\"0.5\"/velocity=\"$1\"/" "$S/tests/data/urdf/vel_arm.urdf" > arm.urdf
  printf 'format: flexmb-model\nversion: 1\nurdf:\n  - file: arm.urdf\n    parent: B0\n' > m.yaml
}
printf 'format: flexmb-scenario\nversion: 1\nmodel: m.yaml\nt_final: 2\ndt: 0.01\ninputs:\n  elbow: 0.1\n' > s.yaml
scen=s.yaml
model 0.5
check urdf s.yaml delbow 0.5 elbow
"$F" info m.yaml --json | grep -q '"name": "elbow", .*"effort": 10, "velocity": 0.5,' ||
  no "info --json: $("$F" info m.yaml --json | grep '"elbow"')"
model 5
quiet urdf_not_reached s.yaml
model 0
quiet urdf_none s.yaml
# a model file's limits.velocity on V1's H5 (theta2)
sed '/- name: H5/a\    limits: {velocity: 0.15}' "$S/models/pre_impact_rigid.yaml" > v1.yaml
sed -e "s|^model: .*|model: v1.yaml|" -e "s|^t_final: .*|t_final: 3|" "$S/models/scenarios/V1.yaml" > v1s.yaml
scen=v1s.yaml
check yaml v1s.yaml dtheta2 0.15 H5
exit $fail
