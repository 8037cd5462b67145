#!/bin/sh
# PNG plots of the shipped studies' summaries (gnuplot): berthing time against the max and
# residual tip deflections of B2 and B11, cubic and quintic; the capture Monte Carlo's
# distributions of the peak contact force and of the tip deflections after capture (the
# residual_tip_deflection_m of the captured cases).
#   tools/plot_studies.sh BERTHING_DIR CAPTURE_DIR OUT_DIR
set -eu
B=$1 C=$2 O=$3
mkdir -p "$O"
col() { # summary.csv, column name -> its number
  head -1 "$1" | tr , '\n' | grep -nxF "$2" | cut -d: -f1
}
pick() { # summary.csv, filter column, value, columns... -> space-separated rows of ok cases
  f=$1 fc=$(col "$1" "$2") fv=$3
  shift 3
  cs=""
  for c in "$@"; do cs="$cs $(col "$f" "$c")"; done
  awk -F, -v fc="$fc" -v fv="$fv" -v cs="$cs" 'NR > 1 && $2 == "ok" && (fc == "" || $fc == fv) {
    n = split(cs, k, " "); line = ""; for (i = 1; i <= n; i++) line = line $k[i] " "; print line }' "$f"
}
for p in cubic quintic; do
  pick "$B/summary.csv" mission.plan.profile $p mission.plan.duration \
    max_tip_deflection_m.tip2_y residual_tip_deflection_m.tip2_y \
    max_tip_deflection_m.tip11_y residual_tip_deflection_m.tip11_y >"$O/berthing_$p.dat"
done
gnuplot <<EOG
set terminal pngcairo size 900,600
set output "$O/berthing_time_B2.png"
set logscale y; set grid; set xlabel "berthing time (s)"; set ylabel "tip deflection of B2 (mm)"
plot "$O/berthing_cubic.dat" u 1:(\$2*1000) w lp t "cubic, max", "" u 1:(\$3*1000) w lp t "cubic, residual", \
     "$O/berthing_quintic.dat" u 1:(\$2*1000) w lp t "quintic, max", "" u 1:(\$3*1000) w lp t "quintic, residual"
set output "$O/berthing_time_B11.png"
set ylabel "tip deflection of B11 (mm)"
plot "$O/berthing_cubic.dat" u 1:(\$4*1000) w lp t "cubic, max", "" u 1:(\$5*1000) w lp t "cubic, residual", \
     "$O/berthing_quintic.dat" u 1:(\$4*1000) w lp t "quintic, max", "" u 1:(\$5*1000) w lp t "quintic, residual"
EOG
pick "$C/summary.csv" "" "" target.angular_velocity_deg[2] target.start.offset[1] \
  max_contact_force_N contact_impulse_Ns captured >"$O/capture_mc.dat"
gnuplot <<EOG
set terminal pngcairo size 900,600
set output "$O/capture_mc_force.png"
set grid; set xlabel "target tumble rate about z (deg/s)"; set ylabel "grasp offset y (mm)"
set cblabel "peak contact force (N)"
plot "$O/capture_mc.dat" u 1:(\$2*1000):3 w p pt 7 ps 1 palette notitle
set output "$O/capture_mc_force_hist.png"
set xlabel "peak contact force (N)"; set ylabel "cases"; unset cblabel
bw = 1; set boxwidth bw; set style fill solid 0.5
plot "$O/capture_mc.dat" u (bw*floor(\$3/bw)+bw/2):(1) smooth freq w boxes notitle
EOG
pick "$C/summary.csv" captured true residual_tip_deflection_m.tip2_y residual_tip_deflection_m.tip3_y \
  residual_tip_deflection_m.tip11_y residual_tip_deflection_m.tip12_y >"$O/capture_mc_tips.dat"
gnuplot <<EOG
set terminal pngcairo size 1000,450
set output "$O/capture_mc_tip_hist.png"
set multiplot layout 1,2 title "tip deflection after capture (max |tip| for t > t_{capture}), captured cases"
set grid; set ylabel "cases"; set style fill transparent solid 0.5
bw = 0.05; set boxwidth bw
set xlabel "robot wings (mm)"
plot "$O/capture_mc_tips.dat" u (bw*floor(\$1*1000/bw)+bw/2):(1) smooth freq w boxes t "B2", \
     "" u (bw*floor(\$2*1000/bw)+bw/2):(1) smooth freq w boxes t "B3"
bw = 2; set boxwidth bw
set xlabel "target wings (mm)"
plot "$O/capture_mc_tips.dat" u (bw*floor(\$3*1000/bw)+bw/2):(1) smooth freq w boxes t "B11", \
     "" u (bw*floor(\$4*1000/bw)+bw/2):(1) smooth freq w boxes t "B12"
unset multiplot
EOG
