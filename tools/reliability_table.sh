#!/bin/bash
# The table of docs/reliability.md, "Every bad input tried": each case of the battery
# (tests/reliability/cases*.tsv) run as the ctest test runs it, with its exit code and the
# first line of its message.   tools/reliability_table.sh [BUILD_DIR] > table.md
set -u
cd "$(dirname "$0")/.."
SRC=$PWD
FLEXMB=$SRC/${1:-build}/flexmb
BAD=$SRC/tests/data/bad
WORK=$(mktemp -d)
export FLEXMB SRC BAD
echo "| case | exit | message (first line) |"
echo "|---|---|---|"
while IFS=$'\t' read -r id code msg cmd; do
  case $id in '' | \#*) continue ;; esac
  W=$WORK/$id && mkdir -p "$W" && export W
  out=$(cd "$W" && timeout 60 bash -c "$cmd" 2>&1)
  rc=$?
  first=$(printf '%s\n' "$out" | grep -m1 -E 'flexmb|error|warning' || printf '%s\n' "$out" | head -1)
  first=${first//|/\\|}
  first=${first//$SRC/<src>}
  first=${first//$WORK\/$id/<scratch>}
  printf '| `%s` | %s | %s |\n' "$id" "$rc" "${first:0:300}"
done < <(cat tests/reliability/cases*.tsv)
rm -rf "$WORK"
