#!/bin/sh
# The plots of docs/stiffening.md: the four spin-up scenarios, the rigid-segment chain
# references written by the test physics/test_spinup (run it first: ctest -R test_spinup),
# gnuplot. Usage: tools/plot_stiffening.sh [BUILD_DIR] (default build).
set -e
B=${1:-build}
OUT=out/stiffening
mkdir -p "$OUT" docs/stiffening
for s in spinup_4 spinup_4_linear spinup_10 spinup_10_linear; do
  "$B/flexmb" run "models/scenarios/$s.yaml" -o "$OUT/$s.csv" -q
done
R="$B/tests"
for f in spinup_chain40_omega4.csv spinup_chain20_omega10.csv; do
  [ -f "$R/$f" ] || { echo "missing $R/$f: run ctest -R test_spinup first" >&2; exit 1; }
done
gnuplot <<GP
set terminal pngcairo size 900,520 font ",11"
set datafile separator ","
set key autotitle columnhead
set grid
set xlabel "t (s)"
set ylabel "tip2\\\\_y (m), lateral tip displacement in the hub frame"
set output "docs/stiffening/spinup_4.png"
set title "Spin-up to 4 rad/s (T = 15 s)"
set yrange [-0.6:0.2]
plot "$OUT/spinup_4.csv" using "t":"tip2_y" with lines lw 2 title "modal, geometric stiffening", \
     "$R/spinup_chain40_omega4.csv" using 1:2 with lines dt 2 lw 2 title "rigid-segment chain, 40 segments", \
     "$OUT/spinup_4_linear.csv" using "t":"tip2_y" with lines lw 1 title "modal, linear (diverges)"
set output "docs/stiffening/spinup_10.png"
set title "Spin-up to 10 rad/s (T = 15 s)"
set yrange [-1.2:0.4]
plot "$OUT/spinup_10.csv" using "t":"tip2_y" with lines lw 2 title "modal, geometric stiffening", \
     "$R/spinup_chain20_omega10.csv" using 1:2 with lines dt 2 lw 2 title "rigid-segment chain, 20 segments", \
     "$OUT/spinup_10_linear.csv" using "t":"tip2_y" with lines lw 1 title "modal, linear (diverges)"
set output "docs/stiffening/spinup_linear_log.png"
set title "The linear model diverges: |tip2\\\\_y| on a log scale"
set logscale y
set yrange [1e-4:1e12]
set ylabel "|tip2\\\\_y| (m)"
plot "$OUT/spinup_4_linear.csv" using "t":(abs(column("tip2_y"))) with lines lw 2 title "linear, 4 rad/s", \
     "$OUT/spinup_10_linear.csv" using "t":(abs(column("tip2_y"))) with lines lw 2 title "linear, 10 rad/s", \
     "$OUT/spinup_4.csv" using "t":(abs(column("tip2_y"))) with lines lw 1 title "stiffened, 4 rad/s", \
     "$OUT/spinup_10.csv" using "t":(abs(column("tip2_y"))) with lines lw 1 title "stiffened, 10 rad/s"
GP
echo "plots in docs/stiffening/"
