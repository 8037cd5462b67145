#!/bin/sh
# The capture summary's tip deflections: with a row at every sample, max_tip_deflection_m is
# the largest |tipN_y| of the rows up to the capture (phase 0 and 1), residual_tip_deflection_m
# that of the rows after it (phase 2, t > t_capture), peak the larger of the two; the capture
# sets the target's wings vibrating (residual > max for B11 and B12). Without a capture the
# residual is null and the peak is the max.   tests/capture/test_capture_tips.sh FLEXMB SOURCE_DIR
set -u
F=$1
S=$2/models/scenarios/capture.yaml
T=$(mktemp -d "${TMPDIR:-/tmp}/flexmb_capture_tips.XXXXXX")
trap 'rm -rf "$T"' EXIT
fail=0
check() { # name, condition result (0 = true)
  if [ "$2" = 0 ]; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi
}
key() { # summary JSON, key -> "tipN_y value" lines of its object
  sed -n "s/^  \"$2\": {\(.*\)},\$/\1/p" "$1" | tr ',' '\n' | tr -d ' "' | tr ':' ' '
}
# max |column| of the CSV rows where phase is before (pre) or after (post) the capture time
csvmax() { # csv, column, pre|post, t_capture
  awk -F, -v c="$2" -v w="$3" -v tc="$4" 'NR == 1 { for (i = 1; i <= NF; i++) k[$i] = i; next }
    { v = $k[c] < 0 ? -$k[c] : $k[c]; p = $k["phase"]
      if ((w == "pre" && p != 2) || (w == "post" && p == 2 && $1 > tc)) m = v > m ? v : m }
    END { printf "%.17g\n", m }' "$1"
}
near() { # a, b: equal to the summary's 10 significant digits
  awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; d = d < 0 ? -d : d; exit !(d <= 1e-9 * (a < 0 ? -a : a)) }'
}

"$F" capture "$S" -q --set t_final=6 --set output_every=1 -o "$T/c.csv" 2>"$T/err.txt" || {
  echo "FAIL: capture run"; cat "$T/err.txt"; exit 1; }
J=$T/c.summary.json
tc=$(sed -n 's/^  "t_capture_s": \(.*\),$/\1/p' "$J")
check "captured" "$(grep -q '"captured": true' "$J"; echo $?)"
n=0
key "$J" max_tip_deflection_m >"$T/max"
key "$J" residual_tip_deflection_m >"$T/res"
key "$J" peak_tip_deflection_m >"$T/peak"
while read -r tip mx; do
  n=$((n + 1))
  rs=$(awk -v t="$tip" '$1 == t { print $2 }' "$T/res")
  pk=$(awk -v t="$tip" '$1 == t { print $2 }' "$T/peak")
  check "$tip max = max over the rows up to the capture" "$(near "$mx" "$(csvmax "$T/c.csv" "$tip" pre "$tc")"; echo $?)"
  check "$tip residual = max over the rows after it" "$(near "$rs" "$(csvmax "$T/c.csv" "$tip" post "$tc")"; echo $?)"
  check "$tip peak = the larger" "$(awk -v a="$mx" -v b="$rs" -v p="$pk" 'BEGIN { exit !(p == (a > b ? a : b)) }'; echo $?)"
done <"$T/max"
check "four wings with a tip" "$([ "$n" = 4 ]; echo $?)"
for tip in tip11_y tip12_y; do
  mx=$(awk -v t="$tip" '$1 == t { print $2 }' "$T/max")
  rs=$(awk -v t="$tip" '$1 == t { print $2 }' "$T/res")
  check "$tip vibrates after the capture" "$(awk -v a="$mx" -v b="$rs" 'BEGIN { exit !(b > a) }'; echo $?)"
done

# no capture (a capture box too tight in angle): the residual is null, the peak the max
"$F" capture "$S" -q --set t_final=6 --set capture.max_angle_deg=0.001 -o "$T/n.csv" 2>"$T/err.txt" || {
  echo "FAIL: run without capture"; cat "$T/err.txt"; exit 1; }
J=$T/n.summary.json
check "not captured" "$(grep -q '"captured": false' "$J"; echo $?)"
check "residual null without a capture" "$(key "$J" residual_tip_deflection_m | awk '$2 != "null" { bad = 1 } END { exit bad || NR != 4 }'; echo $?)"
check "peak = max without a capture" "$([ "$(key "$J" max_tip_deflection_m)" = "$(key "$J" peak_tip_deflection_m)" ]; echo $?)"
exit $fail
