#!/usr/bin/env bash
# Regenerates PNGs equivalent to the paper's Figs. 23-30 (berthing, fast and slow) and
# 32-35 (circle, cubic and quintic phi) from the mission CSVs (gnuplot, Debian gnuplot-nox).
#
#   tools/plot_missions.sh [--run] [--variant table3] [CSV_DIR] [PNG_DIR]
#
# CSV_DIR (default out/missions) holds berthing_fast.csv, berthing_slow.csv, circle_cubic.csv,
# circle_quintic.csv (with --variant table3: *_table3.csv); --run first runs the scenarios
# with build/flexmb (building it if needed). PNGs go to PNG_DIR (default CSV_DIR/png).
set -euo pipefail
cd "$(dirname "$0")/.."
run=0 variant=""
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --run) run=1 ;;
    --variant) variant="_$2"; shift ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) args+=("$1") ;;
  esac
  shift
done
csv=${args[0]:-out/missions}
png=${args[1]:-$csv/png}
mkdir -p "$csv" "$png"
command -v gnuplot > /dev/null || { echo "plot_missions: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
if [ $run = 1 ]; then
  [ -x build/flexmb ] || { cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null && cmake --build build -j2 > /dev/null; }
  for s in berthing_fast berthing_slow circle_cubic circle_quintic; do
    build/flexmb run "models/scenarios/$s$variant.yaml" -o "$csv/$s$variant.csv" -q
  done
fi
for s in berthing_fast berthing_slow circle_cubic circle_quintic; do
  [ -f "$csv/$s$variant.csv" ] || { echo "plot_missions: missing $csv/$s$variant.csv (use --run)" >&2; exit 2; }
done
F="$csv/berthing_fast$variant.csv" S="$csv/berthing_slow$variant.csv"
C="$csv/circle_cubic$variant.csv" Q="$csv/circle_quintic$variant.csv"
tag=${variant:+ (${variant#_} wing frequencies)}
gnuplot <<GP
set datafile separator ','
set terminal pngcairo size 1000,700 font ',11' noenhanced
set grid
d = 180.0/pi
set xlabel 't (s)'

do for [c in "fast slow"] {
  file = (c eq "fast") ? "$F" : "$S"
  n1 = (c eq "fast") ? 23 : 27
  set output sprintf("$png/fig%d_joint_angles_%s$variant.png", n1, c)
  set title sprintf("Fig. %d: joint angles, %ser berthing$tag", n1, c)
  set ylabel 'joint angle (deg)'
  plot for [k=1:7] file using (column("t")):(column(sprintf("theta%d", k))*d) with lines lw 2 title sprintf("theta%d", k)
  set output sprintf("$png/fig%d_base_pose_%s$variant.png", n1+1, c)
  set title sprintf("Fig. %d: pose of the robot base, %ser berthing$tag", n1+1, c)
  set multiplot layout 2,1
  set ylabel 'position (m)'
  plot file using (column("t")):(column("x1")) w l lw 2 t 'x1', '' using (column("t")):(column("y1")) w l lw 2 t 'y1', '' using (column("t")):(column("z1")) w l lw 2 t 'z1'
  set ylabel 'attitude (deg)'
  plot file using (column("t")):(column("alpha1")*d) w l lw 2 t 'alpha1', '' using (column("t")):(column("beta1")*d) w l lw 2 t 'beta1', '' using (column("t")):(column("gamma1")*d) w l lw 2 t 'gamma1'
  unset multiplot
  set output sprintf("$png/fig%d_target_pose_%s$variant.png", n1+2, c)
  set title sprintf("Fig. %d: pose of the target spacecraft, %ser berthing$tag", n1+2, c)
  set multiplot layout 2,1
  set ylabel 'position (m)'
  plot file using (column("t")):(column("target_x")) w l lw 2 t 'x', '' using (column("t")):(column("target_y")) w l lw 2 t 'y', '' using (column("t")):(column("target_z")) w l lw 2 t 'z'
  set ylabel 'attitude (deg)'
  plot file using (column("t")):(column("target_alpha")*d) w l lw 2 t 'alpha', '' using (column("t")):(column("target_beta")*d) w l lw 2 t 'beta', '' using (column("t")):(column("target_gamma")*d) w l lw 2 t 'gamma'
  unset multiplot
  set output sprintf("$png/fig%d_wing_vibration_%s$variant.png", n1+3, c)
  set title sprintf("Fig. %d: solar-wing tip deflection, %ser berthing$tag", n1+3, c)
  set multiplot layout 2,1
  set ylabel 'B11 tip y (mm)'
  plot file using (column("t")):(column("tip11_y")*1e3) w l lw 2 t 'B11 (H)'
  set ylabel 'B2 tip y (mm)'
  plot file using (column("t")):(column("tip2_y")*1e3) w l lw 2 t 'B2 (G)'
  unset multiplot
}

set output "$png/fig32_phi$variant.png"
set title "Fig. 32: planned phi, cubic and quintic"
set ylabel 'phi (deg)'
plot "$C" using (column("t")):(column("phi")*d) w l lw 2 t 'cubic (eq. 135)', "$Q" using (column("t")):(column("phi")*d) w l lw 2 t 'quintic (eq. 137)'

set output "$png/fig33_wing_vibration_circle$variant.png"
set title "Fig. 33: tip deflection, cubic vs quintic phi$tag"
set multiplot layout 2,1
set ylabel '(a) B2 tip y (mm)'
plot "$C" using (column("t")):(column("tip2_y")*1e3) w l lw 2 t 'cubic', "$Q" using (column("t")):(column("tip2_y")*1e3) w l lw 2 t 'quintic'
set ylabel '(b) B11 tip y (mm)'
plot "$C" using (column("t")):(column("tip11_y")*1e3) w l lw 2 t 'cubic', "$Q" using (column("t")):(column("tip11_y")*1e3) w l lw 2 t 'quintic'
unset multiplot

set output "$png/fig34_residual_vibration$variant.png"
set title "Fig. 34: residual vibration after the lock (t > 75 s)$tag"
set xrange [75:*]
set multiplot layout 2,1
set ylabel '(a) B2 tip y (mm)'
plot "$C" using (column("t")):(column("tip2_y")*1e3) w l lw 2 t 'cubic', "$Q" using (column("t")):(column("tip2_y")*1e3) w l lw 2 t 'quintic'
set ylabel '(b) B11 tip y (mm)'
plot "$C" using (column("t")):(column("tip11_y")*1e3) w l lw 2 t 'cubic', "$Q" using (column("t")):(column("tip11_y")*1e3) w l lw 2 t 'quintic'
unset multiplot

set output "$png/fig35_base_attitude_residual$variant.png"
set title "Fig. 35: base attitude from the residual vibration (t > 75 s)$tag"
set multiplot layout 2,1
set ylabel 'attitude (deg)'
plot for [a in "alpha1 beta1 gamma1"] "$C" using (column("t")):(column(a)*d) w l lw 2 t a.' cubic', for [a in "alpha1 beta1 gamma1"] "$Q" using (column("t")):(column(a)*d) w l lw 2 dt 2 t a.' quintic'
set ylabel 'rate (deg/s)'
plot for [a in "dalpha1 dbeta1 dgamma1"] "$C" using (column("t")):(column(a)*d) w l lw 2 t a.' cubic', for [a in "dalpha1 dbeta1 dgamma1"] "$Q" using (column("t")):(column(a)*d) w l lw 2 dt 2 t a.' quintic'
unset multiplot
GP
ls "$png"/*.png | wc -l | xargs echo "plot_missions: PNGs written to $png:"
