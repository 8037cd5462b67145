#!/bin/sh
# The boundary of a shared library: its exported dynamic symbols (nm -D --defined-only) must be
# exactly the functions its public headers declare with FMB_API (include/flexmb/export.h).
#   tools/check_exports.sh LIBRARY.so HEADER...   exit 1 and the differences, one per line
# e.g. tools/check_exports.sh build-shared/libflexmb.so include/flexmb/[!f]*.h include/flexmb/f[!e]*.h
[ $# -ge 2 ] || { echo "usage: $0 LIBRARY.so HEADER..." >&2; exit 2; }
lib=$1
shift
[ -f "$lib" ] || { echo "check_exports: no library $lib" >&2; exit 2; }
work=$(mktemp -d) || exit 2
trap 'rm -rf "$work"' EXIT

# declared: the name before the first '(' of each declaration that begins with FMB_API (a
# declaration may continue on the next lines: joined up to its ';')
awk '/^FMB_API/ { d = $0; while (d !~ /;/ && (getline l) > 0) d = d " " l;
                  sub(/\(.*/, "", d); n = split(d, w, /[^A-Za-z0-9_]+/); print w[n] }' "$@" |
  sort -u > "$work/declared"
# exported: every defined dynamic symbol but the linker's own
nm -D --defined-only "$lib" | awk 'NF == 3 { print $3 }' | sed 's/@.*//' |
  grep -v -x -e _init -e _fini -e _edata -e _end -e __bss_start | sort -u > "$work/exported"
[ -s "$work/declared" ] || { echo "check_exports: no FMB_API declaration in $*" >&2; exit 2; }

bad=0
# a declaration the headers forgot to mark (a function declared at the start of a line)
grep -n -E '^(const |unsigned |struct |enum )*[a-z_0-9]+[ *]+[A-Za-z_0-9]+\(' "$@" |
  grep -v -E ':[0-9]+:(typedef|return|if|while|for|switch) ' > "$work/unmarked"
while IFS= read -r l; do
  echo "$l: declared without FMB_API"
  bad=1
done < "$work/unmarked"
for s in $(comm -23 "$work/exported" "$work/declared"); do
  echo "$lib: exports $s, which no public header declares"
  bad=1
done
for s in $(comm -13 "$work/exported" "$work/declared"); do
  echo "$lib: does not export $s, declared FMB_API"
  bad=1
done
[ $bad = 0 ] && echo "exports: $(basename "$lib") exports its $(wc -l < "$work/declared") public functions and nothing else"
exit $bad
