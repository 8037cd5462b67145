/* flexmb run SCENARIO -o OUT.csv for a scenario with a mission: section (docs/missions.md):
 * the closed loop of planner, controller and plant; OUT.csv as for any run, the summary on
 * stderr and as JSON in OUT.summary.json. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "flexmb/mission.h"

/* OUT.csv -> OUT.summary.json (OUT.summary.json beside any other name) */
static void summary_path(const char *csv, char *buf, size_t n) {
  size_t len = strlen(csv);
  if (len > 4 && !strcmp(csv + len - 4, ".csv"))
    len -= 4;
  snprintf(buf, n, "%.*s.summary.json", (int)len, csv);
}

int fmb_cli_run_mission(fmb_scenario *sc, const fmb_run_options *ro, const char *scen,
                        const char *out, int quiet) {
  fmb_error err;
  static fmb_mission ms; /* large: keep it off the stack */
  if (fmb_mission_load(sc, &ms, &err) != FMB_OK)
    return fmb_cli_report(&err);
  fmb_mission_summary sum;
  fmb_status st = fmb_mission_run(sc, &ms, ro, out, &sum, &err);
  if (st != FMB_OK)
    return fmb_cli_report(&err);
  char js[FMB_PATH_MAX + 32] = "";
  if (out) {
    summary_path(out, js, sizeof js);
    if (fmb_mission_write_summary(js, sc, &ms, &sum, &err) != FMB_OK)
      return fmb_cli_report(&err);
  }
  if (!quiet) {
    fprintf(stderr, "flexmb: %s: %ld steps of %g s to t = %g s in %.3f s; %ld rows -> %s\n", scen,
            sum.steps, ro && ro->dt_set ? ro->dt : sc->dt, sum.t_end, sum.wall_s, sum.rows,
            out ? sum.csv_path : "(none)");
    fmb_mission_print_summary(stderr, &ms, &sum);
    if (out)
      fprintf(stderr, "flexmb: summary -> %s\n", js);
  }
  return 0;
}
