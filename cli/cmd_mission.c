/* flexmb run SCENARIO -o OUT.csv for a scenario with a mission: section (docs/missions.md):
 * the closed loop of planner, controller and plant (fmb_run_file_exec); OUT.csv as for any
 * run, the summary on stderr and as JSON in OUT.summary.json. */
#include <stdio.h>

#include "cli.h"
#include "flexmb/mission.h"

void fmb_cli_mission_report(const fmb_loaded_run *lr, const char *scen, const char *out) {
  const fmb_mission_summary *sum = lr->mission_summary;
  fmb_cli_print_health_warning(&sum->run.health);
  fprintf(stderr, "flexmb: %s: %ld steps of %g s to t = %g s in %.3f s; %ld rows -> %s\n", scen,
          sum->run.steps, sum->run.dt, sum->run.t_end, sum->run.wall_s, sum->run.rows,
          out ? sum->run.out_path : "(none)");
  fmb_mission_print_summary(stderr, lr->mission, sum);
  if (sum->run.summary_path[0])
    fprintf(stderr, "flexmb: summary -> %s\n", sum->run.summary_path);
}
