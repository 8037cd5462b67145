/* Tests of src/run/run_core.c: the step count of a run, t_final / dt rounded up, and a count
 * too large for any run refused as an input error before anything is integrated (it was
 * converted to long unchecked: undefined for inf or > 9.2e18, clang's float-cast-overflow). */
#include <stdio.h>
#include <string.h>

#include "flexmb/files.h"
#include "flexmb/run.h"
#include "testerror.h"
#include "testutil.h"

#define SCEN(name) FLEXMB_SOURCE_DIR "/models/scenarios/" name

/* Run V1 with these t_final and dt, no CSV. */
static fmb_status run(double t_final, double dt, fmb_run_report *rep, fmb_error *err) {
  fmb_scenario *sc = fmb_scenario_load(SCEN("V1.yaml"), err);
  CHECK(sc != NULL);
  if (!sc)
    return FMB_ERR_INPUT;
  fmb_run_options o;
  fmb_run_options_default(&o);
  o.t_final_set = o.dt_set = 1;
  o.t_final = t_final;
  o.dt = dt;
  memset(rep, 0, sizeof *rep);
  fmb_status st = fmb_run_scenario(sc, &o, NULL, rep, err);
  fmb_scenario_free(sc);
  return st;
}

static void test_step_count(void) {
  fmb_run_report rep;
  fmb_error e;
  CHECK(run(0.05, 0.01, &rep, &e) == FMB_OK);
  CHECK(rep.steps == 5 && rep.completed && rep.t_end == 0.05);
  CHECK(run(0.055, 0.01, &rep, &e) == FMB_OK); /* the last step shortened */
  CHECK(rep.steps == 6 && rep.completed && rep.t_end == 0.055);
}

static void test_too_many_steps(void) {
  fmb_run_report rep;
  fmb_error e;
  const double cases[][2] = {{1e300, 1e-300}, {1e6, 1e-300}, {2e13, 0.01}};
  for (int k = 0; k < 3; k++) {
    CHECK(run(cases[k][0], cases[k][1], &rep, &e) == FMB_ERR_INPUT);
    check_error(&e, FMB_ERR_INPUT, "V1.yaml", 0, "more than the 1e12 a run can take");
    CHECK(!strcmp(e.where, "dt") && rep.steps == 0);
  }
}

int main(void) {
  RUN_CASE(test_step_count());
  RUN_CASE(test_too_many_steps());
  TEST_MAIN_END();
}
