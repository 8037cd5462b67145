#!/bin/sh
# flexmb run --no-output --summary-json FILE: the summary of a run without its CSV equals the
# summary of the same run with it (every key but wall_s and the csv path) for a plain run, a
# mission and a capture; a failed run's summary is FILE.partial and a stale FILE is removed;
# a summary that would overwrite the scenario is refused.
#   tests/run/test_summary_only.sh FLEXMB SOURCE_DIR
set -u
F=$1
SRC=$2
. "$SRC/tests/shell/check.sh"
scratch summary_only
# the keys that must agree: all but the wall time and the CSV's name
keys() { grep -v -e '"wall_s"' -e '"csv"' "$1"; }
same() { keys "$1" >"$T/a.txt" && keys "$2" >"$T/b.txt" && cmp -s "$T/a.txt" "$T/b.txt"; }

S=$SRC/models/scenarios
for c in "V1 run $S/V1.yaml" "mission run $S/berthing_fast.yaml --set t_final=8" \
  "capture capture $S/capture.yaml --t-final 3"; do
  set -- $c
  id=$1 cmd=$2 scen=$3
  shift 3
  "$F" "$cmd" "$scen" -q -o "$T/$id.csv" "$@"
  "$F" "$cmd" "$scen" -q --no-output --summary-json "$T/$id.only.json" "$@"
  check "$id: exit 0" test $? = 0
  check "$id: the same summary without the CSV" same "$T/$id.summary.json" "$T/$id.only.json"
  check "$id: rows counted without the CSV" grep -q '"rows": [1-9]' "$T/$id.only.json"
  check "$id: no CSV written" test ! -e "$T/$id.only.csv" -a ! -e "$T/$id.only.json.csv"
done

# -o with --summary-json: the summary goes where it is asked, not beside the CSV
"$F" run "$S/V1.yaml" -q -o "$T/both.csv" --summary-json "$T/elsewhere.json"
check "with a CSV: the summary where it is asked" test -f "$T/elsewhere.json" -a ! -e "$T/both.summary.json"
check "with a CSV: the same summary" same "$T/V1.summary.json" "$T/elsewhere.json"

# a failed run: FILE.partial, no FILE (a stale one from an earlier run removed)
cp "$T/V1.only.json" "$T/fail.json"
"$F" run "$S/V1.yaml" -q --no-output --summary-json "$T/fail.json" --max-energy-drift 1e-15 \
  2>"$T/fail.err"
check "a failed run exits 3" test $? = 3
check "a failed run: no summary that looks complete" test ! -e "$T/fail.json"
check "a failed run: its summary as .partial" grep -q '"completed": false' "$T/fail.json.partial"

mkdir "$T/sc" && cp "$S/V1.yaml" "$T/sc/scen.yaml" && cp "$SRC/models/pre_impact_rigid.yaml" "$T/"
"$F" run "$T/sc/scen.yaml" -q --no-output --summary-json "$T/sc/scen.yaml" 2>"$T/self.err"
check "a summary over the scenario is refused" test $? = 2
check "  naming --summary-json" grep -q 'summary-json' "$T/self.err"
check "  and the scenario unchanged" cmp -s "$S/V1.yaml" "$T/sc/scen.yaml"
exit $fail
