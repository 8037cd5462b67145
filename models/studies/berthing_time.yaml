# Paper §7 conclusions 1-2: the berthing movement time from 10 to 200 s, cubic and quintic
# joint profiles; max (during the motion) and residual (after the lock) tip deflections of the
# robot wing B2 and the target wing B11; t_final 260 s leaves 60 s after the longest movement.
# Run: flexmb sweep models/studies/berthing_time.yaml -o out/berthing_time -j 2
#      tools/plot_studies.sh out/berthing_time   (PNG plots, gnuplot)
format: flexmb-study
version: 1
scenario: ../scenarios/berthing_fast.yaml
set: {t_final: 260}
grid:
  mission.plan.profile: [cubic, quintic]
  mission.plan.duration: {linspace: [10, 200, 20]}
