/* flexmb run SCENARIO -o OUT.csv for a scenario with a mission: section (docs/missions.md):
 * the closed loop of planner, controller and plant; OUT.csv as for any run, the summary on
 * stderr and as JSON in OUT.summary.json. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "flexmb/mission.h"

int fmb_cli_run_mission(fmb_scenario *sc, const fmb_run_options *ro, const char *scen,
                        const char *out, int quiet) {
  fmb_error err;
  static fmb_mission ms; /* large: keep it off the stack */
  if (fmb_mission_load(sc, &ms, &err) != FMB_OK)
    return fmb_cli_report(&err);
  fmb_mission_summary sum;
  fmb_status st = fmb_mission_run(sc, &ms, ro, out, &sum, &err);
  fmb_cli_print_joint_events(&sum.run.health);
  if (st != FMB_OK)
    return fmb_cli_report(&err);
  if (!quiet) {
    fmb_cli_print_health_warning(&sum.run.health);
    fprintf(stderr, "flexmb: %s: %ld steps of %g s to t = %g s in %.3f s; %ld rows -> %s\n", scen,
            sum.run.steps, sum.run.dt, sum.run.t_end, sum.run.wall_s, sum.run.rows,
            out ? sum.run.out_path : "(none)");
    fmb_mission_print_summary(stderr, &ms, &sum);
    if (sum.run.summary_path[0])
      fprintf(stderr, "flexmb: summary -> %s\n", sum.run.summary_path);
  }
  return 0;
}
