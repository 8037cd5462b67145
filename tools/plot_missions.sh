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
# the target centroid C'10 and frame (Figs. 25, 29), the base attitude since the lock (Fig. 35)
py=/usr/bin/python3; [ -x "$py" ] || py=python3
"$py" tools/mission_target.py "$F" "$png/target_fast$variant.dat"
"$py" tools/mission_target.py "$S" "$png/target_slow$variant.dat"
"$py" tools/mission_target.py "$C" "$png/base_cubic$variant.dat" --lock 75
"$py" tools/mission_target.py "$Q" "$png/base_quintic$variant.dat" --lock 75
tag=${variant:+ (${variant#_} wing frequencies)}
gnuplot <<GP
set datafile separator ','
set terminal pngcairo size 1000,700 font ',11' noenhanced
set grid
set key outside right top
# one strong colour per curve (theta1..7, x y z, ...), no pale yellow
do for [k=1:7] { set linetype k lc rgb word("#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #17becf #8c564b", k) }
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
  tfile = sprintf("$png/target_%s$variant.dat", c)
  set output sprintf("$png/fig%d_target_pose_%s$variant.png", n1+2, c)
  set multiplot layout 2,1 title sprintf("Fig. %d: pose of the target spacecraft (centroid C'10, target frame; inertial), %ser berthing$tag", n1+2, c)
  set title ''
  set ylabel "C'10 position (m)"
  plot tfile using "t":"cx" w l lw 2 t "x", '' using "t":"cy" w l lw 2 t "y", '' using "t":"cz" w l lw 2 t "z"
  set ylabel 'attitude, x-y-z Euler (deg)'
  plot tfile using "t":"calpha" w l lw 2 t 'alpha', '' using "t":"cbeta" w l lw 2 t 'beta', '' using "t":"cgamma" w l lw 2 t 'gamma'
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
set multiplot layout 2,1 title "Fig. 35: base attitude from the residual vibration (t > 75 s)$tag"
set title ''
array col[3] = ["#1f77b4", "#d62728", "#2ca02c"]
e = "alpha1 beta1 gamma1"
set ylabel 'change since the lock (1e-3 deg)'
plot for [i=1:3] "$png/base_cubic$variant.dat" using "t":(column(i+7)*1e3) w l lw 2 lc rgb col[i] t word(e, i).' cubic', \
     for [i=1:3] "$png/base_quintic$variant.dat" using "t":(column(i+7)*1e3) w l lw 2 dt 2 lc rgb col[i] t word(e, i).' quintic'
set ylabel 'Euler-angle rates (1e-3 deg/s)'
plot for [i=1:3] "$C" using (column("t")):(column("d".word(e, i))*d*1e3) w l lw 2 lc rgb col[i] t 'd'.word(e, i).' cubic', \
     for [i=1:3] "$Q" using (column("t")):(column("d".word(e, i))*d*1e3) w l lw 2 dt 2 lc rgb col[i] t 'd'.word(e, i).' quintic'
unset multiplot
GP
ls "$png"/*.png | wc -l | xargs echo "plot_missions: PNGs written to $png:"
