#!/bin/sh
# docs/own_spacecraft.md stays true: every ```sh block of the page runs, in order, in a copy of
# the checkout's files the page uses (models/examples and models/structures, the plot script;
# build/ holding the built programs), and every line of the ```text block after a command
# block (but "...") is a line of that block's output, and the plot must be a PNG. (The modal
# file the page regenerates is compared with the shipped one, within the rounding floor of its
# modes, by tests/fe/test_fe_wings.c.)
#   tests/examples/test_tutorial.sh FLEXMB SOURCE_DIR [FLEXMB_VS_MUJOCO]
set -u
F=$1 S=$2 V=${3:-}
T=$(mktemp -d "${TMPDIR:-/tmp}/flexmb_tutorial.XXXXXX")
trap 'rm -rf "$T"' EXIT
mkdir -p "$T/build" "$T/models" "$T/tools" "$T/docs/img"
ln -s "$F" "$T/build/flexmb"
[ -n "$V" ] && [ -x "$V" ] && ln -s "$V" "$T/build/flexmb_vs_mujoco"
cp -R "$S/models/examples" "$S/models/structures" "$T/models/"
cp "$S/tools/plot_own_spacecraft.sh" "$T/tools/"
# split the page into numbered blocks: B.n.sh (commands) and B.n.text (expected lines)
awk -v dir="$T" '
  /^```sh$/   { n++; out = dir "/B." n ".sh"; next }
  /^```text$/ { out = dir "/B." n ".text"; next }
  /^```/      { out = ""; next }
  out != ""   { print > out }
' "$S/docs/own_spacecraft.md"
fail=0 n=0
for b in $(ls "$T"/B.*.sh | sort -t. -k2 -n); do
  n=$((n + 1))
  if grep -q 'flexmb_vs_mujoco' "$b" && [ ! -e "$T/build/flexmb_vs_mujoco" ]; then
    echo "skip: block $n (flexmb_vs_mujoco is not built: no MuJoCo)"; continue
  fi
  if grep -q 'plot_own_spacecraft' "$b" && ! command -v gnuplot > /dev/null; then
    echo "skip: block $n (no gnuplot)"; continue
  fi
  (cd "$T" && sh -e "$b") > "$T/out.txt" 2>&1
  rc=$?
  if [ $rc != 0 ]; then
    echo "FAIL: block $n exited $rc:"; cat "$b"; cat "$T/out.txt"; fail=1; continue
  fi
  txt=${b%.sh}.text
  if [ -f "$txt" ]; then
    while IFS= read -r line; do
      [ "$line" = "..." ] && continue
      grep -qxF -- "$line" "$T/out.txt" ||
        { echo "FAIL: block $n: the page shows a line the command does not print:"; echo "  $line"; fail=1; }
    done < "$txt"
  fi
  echo "ok: block $n: $(head -n 1 "$b")"
done
[ "$n" -ge 6 ] || { echo "FAIL: only $n command blocks found in the page"; fail=1; }
if command -v gnuplot > /dev/null; then
  head -c 8 "$T/docs/img/own_spacecraft.png" | od -An -c | grep -q 'P   N   G' ||
    { echo "FAIL: the plot is not a PNG"; fail=1; }
fi
exit $fail
