#!/bin/sh
# Draws the run of the own-spacecraft example (docs/own_spacecraft.md) in one PNG (gnuplot,
# Debian gnuplot-nox): the arm's joint angles, the bus attitude and position, and the two
# solar panels' tip deflections.
#
#   tools/plot_own_spacecraft.sh [CSV] [PNG]
#
# CSV defaults to out/own_spacecraft.csv (build/flexmb run
# models/examples/scenarios/own_spacecraft.yaml -o out/own_spacecraft.csv), PNG to
# docs/img/own_spacecraft.png.
set -eu
csv=${1:-out/own_spacecraft.csv}
png=${2:-docs/img/own_spacecraft.png}
command -v gnuplot > /dev/null ||
  { echo "plot_own_spacecraft: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
[ -f "$csv" ] || { echo "plot_own_spacecraft: no $csv (run the scenario first)" >&2; exit 2; }
mkdir -p "$(dirname "$png")"
gnuplot <<GP
set datafile separator ','
set terminal pngcairo size 1200,800 font ',11' noenhanced
set output "$png"
set grid
set key top right
d = 180.0/pi
set xlabel 't (s)'
set multiplot layout 2,2 title "own spacecraft: KUKA iiwa unfolds on a free-floating bus with two flexible panels"
set title 'arm joint angles (deg)'
set yrange [-100:150]
set key top right horizontal maxrows 2
plot for [k=1:7] "$csv" using (column("t")):(column(sprintf("iiwa_joint_%d", k))*d) with lines lw 2 title sprintf("joint %d", k)
set title 'bus attitude, x-y-z Euler angles (deg)'
set autoscale y
set key default
set key top right
plot "$csv" using (column("t")):(column("bus_roll")*d) w l lw 2 t 'roll', \
     "" using (column("t")):(column("bus_pitch")*d) w l lw 2 t 'pitch', \
     "" using (column("t")):(column("bus_yaw")*d) w l lw 2 t 'yaw'
set title 'bus position (mm)'
plot "$csv" using (column("t")):(column("bus_x")*1e3) w l lw 2 t 'x', \
     "" using (column("t")):(column("bus_y")*1e3) w l lw 2 t 'y', \
     "" using (column("t")):(column("bus_z")*1e3) w l lw 2 t 'z'
set title 'panel tip deflection, normal to the panel (mm)'
plot "$csv" using (column("t")):(column("tipPANEL_L_y")*1e3) w l lw 2 t 'PANEL_L (+y)', \
     "" using (column("t")):(column("tipPANEL_R_y")*1e3) w l lw 2 t 'PANEL_R (-y)'
unset multiplot
GP
echo "plot_own_spacecraft: $png"
