#!/bin/sh
# flexmb sweep against single runs: a study's rows (and, kept, each case's CSV) equal the
# single `flexmb run` of the same case bit for bit, for -j 1, -j 2, two merged shards and
# mpirun -np 2 (when built with MPI); a killed sweep resumes with every case once; a bad-input
# case and a diverging case are reported in their rows while the others complete.
#   tests/study/test_sweep.sh FLEXMB SOURCE_DIR
set -u
F=$1
SRC=$2
. "$SRC/tests/shell/check.sh"
scratch sweep_test
# summary.csv without the wall-time columns (the only ones that differ between runs); with
# "message", without the last column (a message may hold commas: the rest of the line goes)
strip() { # file [message]
  awk -F, -v msg="${2:-}" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i ~ /wall_s$/) drop[i] = 1
                                     last = msg == "message" && $NF == "message" ? NF - 1 : 0 }
           { n = last ? last : NF; line = ""
             for (i = 1; i <= n; i++) if (!drop[i]) line = line $i ","; print line }' "$1"
}
same_summary() { strip "$1/summary.csv" "${3:-}" >"$T/a.txt" && strip "$2/summary.csv" "${3:-}" >"$T/b.txt" && cmp -s "$T/a.txt" "$T/b.txt"; }

cat >"$T/study.yaml" <<EOS
format: flexmb-study
version: 1
scenario: $SRC/models/scenarios/berthing_fast.yaml
set: {t_final: 6}
keep: csv
grid:
  mission.plan.duration: [4, 0.02, 5]
  mission.plan.profile: [cubic, quartic, quintic]
EOS
"$F" sweep "$T/study.yaml" -o "$T/j1" -j 1 -q
check "exit 1 when cases fail" test $? = 1
n=$(($(wc -l <"$T/j1/summary.csv") - 1))
check "9 rows" test "$n" = 9
check "the bad-input case in its row" grep -q '^c0001,bad input,4,quartic,.*quartic' "$T/j1/summary.csv"
check "the diverging case in its row" grep -q '^c0003,numerical failure,0.02,cubic,' "$T/j1/summary.csv"
check "the others complete" test "$(grep -c ',ok,' "$T/j1/summary.csv")" = 4

# every ok case: its CSV and its summary metrics equal the single run's
while IFS="$(printf '\t')" read -r id dur prof; do
  [ "$id" = case ] && continue
  grep -q "^$id,ok," "$T/j1/summary.csv" || continue
  "$F" run "$SRC/models/scenarios/berthing_fast.yaml" -q -o "$T/single_$id.csv" --set t_final=6 \
    --set "mission.plan.duration=$dur" --set "mission.plan.profile=$prof"
  check "$id: CSV equals the single run" cmp -s "$T/single_$id.csv" "$T/j1/cases/$id/out.csv"
  v=$(grep -o '"tip11_y": [^,}]*' "$T/single_$id.summary.json" | sed -n 2p | cut -d' ' -f2)
  check "$id: residual tip11_y in the row" grep -q "^$id,ok,.*,$v," "$T/j1/summary.csv"
done <"$T/j1/cases.tsv"

"$F" sweep "$T/study.yaml" -o "$T/j2" -j 2 -q
check "-j 2 equals -j 1" same_summary "$T/j1" "$T/j2"
# keep: summary runs its cases without a CSV: the same rows (a failed case's message then
# names no kept rows), and only the results stay
sed 's/^keep: csv$/keep: summary/' "$T/study.yaml" >"$T/study_summary.yaml"
"$F" sweep "$T/study_summary.yaml" -o "$T/ks" -j 2 -q
check "keep: summary equals keep: csv" same_summary "$T/j1" "$T/ks" message
check "  and its failed cases' messages name no CSV" test "$(grep -c 'rows computed are kept' "$T/ks/summary.csv")" = 0
check "keep: summary keeps only the results" \
  test "$(find "$T/ks/cases" -type f ! -name result.tsv | wc -l)" = 0
for i in 1 2; do "$F" sweep "$T/study.yaml" -o "$T/s$i" -j 1 -q --shard $i/2; done
"$F" sweep --merge "$T/s1" "$T/s2" -o "$T/merged"
check "two merged shards equal -j 1" same_summary "$T/j1" "$T/merged"
"$F" sweep --merge "$T/s1" -o "$T/half" 2>/dev/null
check "a merge missing a shard is refused" test $? = 2
if command -v mpirun >/dev/null 2>&1 && "$F" sweep --help | grep -q mpirun; then
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    mpirun --oversubscribe -np 2 "$F" sweep "$T/study.yaml" -o "$T/mpi" -q
  check "mpirun -np 2 equals -j 1" same_summary "$T/j1" "$T/mpi"
  check "the ranks claimed every case once" test "$(ls "$T"/mpi/cases/*/claim | wc -l)" = 9
  # a case whose rank was killed: its claim stays, its result is missing; a resume under
  # mpirun clears the claim and runs it again
  rm "$T/mpi/cases/c0004/result.tsv" "$T/mpi/summary.csv"
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
    mpirun --oversubscribe -np 2 "$F" sweep "$T/study.yaml" -o "$T/mpi" -q --resume
  check "mpirun resume runs the case left claimed" test -f "$T/mpi/cases/c0004/result.tsv"
  check "mpirun resume equals -j 1" same_summary "$T/j1" "$T/mpi"
fi

# resume: kill the sweep once a case is done, resume, every case once
"$F" sweep "$T/study.yaml" -o "$T/r" -j 1 -q &
pid=$!
tries=0 # at most 60 s: a sweep that never gets there fails the test, it does not hang it
while [ ! -f "$T/r/cases/c0002/result.tsv" ] && [ $tries -lt 1200 ]; do
  sleep 0.05
  tries=$((tries + 1))
done
kill -9 $pid
wait $pid 2>/dev/null
check "killed mid-sweep" test ! -f "$T/r/summary.csv"
"$F" sweep "$T/study.yaml" -o "$T/r" -j 2 -q --resume
check "resumed sweep equals -j 1" same_summary "$T/j1" "$T/r"
check "every case once" test "$(cut -d, -f1 "$T/r/summary.csv" | sort | uniq -d | wc -l)" = 0
"$F" sweep "$T/study.yaml" -o "$T/r" -q 2>/dev/null
check "a second sweep into the same directory is refused" test $? = 2

# the modal files the sweep reads once are the cases' only when loaded alike: a case that keeps
# fewer modes of the same file (B2, B3) gets its own parse, the single run's numbers
cat >"$T/modes.yaml" <<EOS
format: flexmb-study
version: 1
scenario: $SRC/models/scenarios/berthing_fast.yaml
set: {t_final: 2}
keep: csv
grid:
  model.bodies.B2.flexible.modes: [2, 3]
EOS
"$F" sweep "$T/modes.yaml" -o "$T/modes" -j 2 -q
for m in 2 3; do
  id=$(awk -F'\t' -v m=$m '$2 == m { print $1 }' "$T/modes/cases.tsv")
  "$F" run "$SRC/models/scenarios/berthing_fast.yaml" -q -o "$T/modes_$m.csv" --set t_final=2 \
    --set "model.bodies.B2.flexible.modes=$m"
  check "B2 with $m modes: CSV equals the single run" cmp -s "$T/modes_$m.csv" "$T/modes/cases/$id/out.csv"
done

# a case that crashes takes only its worker down: its row says so, a new worker runs the rest
cat >"$T/crash.yaml" <<EOS
format: flexmb-study
version: 1
scenario: $SRC/models/scenarios/berthing_fast.yaml
grid:
  mission.plan.duration: [20, 21, 22, 23]
EOS
"$F" sweep "$T/crash.yaml" -o "$T/crash" -j 1 -q &
pid=$!
tries=0
while [ ! -f "$T/crash/cases/c0001/log.txt" ] && [ $tries -lt 1200 ]; do
  sleep 0.01
  tries=$((tries + 1))
done
kill -SEGV "$(pgrep -P $pid)"
wait $pid
check "a crashed case: exit 1" test $? = 1
check "  its row says so" grep -q '^c0001,crashed (signal 11),' "$T/crash/summary.csv"
check "  the others complete" test "$(grep -c ',ok,' "$T/crash/summary.csv")" = 3
exit $fail
