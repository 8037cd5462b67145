/* SUNDIALS integrators (src/integrate/sundials.c): every adaptive method, run at a tight
 * tolerance on V2 for 3 s, agrees with Gill at a small step (whose own error there is below
 * 1e-11 rad, measured in test_convergence), reports consistent statistics, and keeps the
 * momentum of the free-floating system to its tolerance. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexmb/run.h"
#include "testmodels.h"
#include "testutil.h"

static double last_theta(const char *csv, const char *col) {
  FILE *fp = fopen(csv, "r");
  char line[16384], hdr[16384];
  double v = NAN;
  if (!fp)
    return v;
  if (!fgets(hdr, sizeof hdr, fp)) {
    fclose(fp);
    return v;
  }
  int idx = -1, k = 0;
  for (char *tok = strtok(hdr, ",\n"); tok; tok = strtok(NULL, ",\n"), k++)
    if (!strcmp(tok, col))
      idx = k;
  while (fgets(line, sizeof line, fp)) {
    k = 0;
    for (char *tok = strtok(line, ",\n"); tok; tok = strtok(NULL, ",\n"), k++)
      if (k == idx)
        v = strtod(tok, NULL);
  }
  fclose(fp);
  return v;
}

int main(void) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V2.yaml");
  CHECK(sc != NULL);
  if (!sc)
    TEST_MAIN_END();
  fmb_run_options ro;
  fmb_run_options_default(&ro);
  ro.t_final_set = 1, ro.t_final = 3.0;
  ro.dt_set = 1, ro.dt = 0.001;
  ro.output_every_set = 1, ro.output_every = 100;
  fmb_run_report rep;
  fmb_error err;
  CHECK(fmb_run_scenario(sc, &ro, "sun_gill.csv", &rep, &err) == FMB_OK);
  const char *cols[3] = {"theta1", "theta7", "alpha1"};
  double ref[3];
  for (int c = 0; c < 3; c++)
    ref[c] = last_theta("sun_gill.csv", cols[c]);
  const fmb_method methods[4] = {FMB_METHOD_CVODE_BDF, FMB_METHOD_CVODE_ADAMS,
                                 FMB_METHOD_ARKODE_ERK, FMB_METHOD_ARKODE_DIRK};
  for (int k = 0; k < 4; k++) {
    fmb_run_options o = ro;
    o.method_set = 1, o.method = methods[k];
    o.dt = 0.1, o.output_every = 1; /* output interval for the adaptive methods */
    o.rtol_set = o.atol_set = 1;
    o.rtol = 1e-10, o.atol = 1e-12;
    fmb_status st = fmb_run_scenario(sc, &o, "sun_m.csv", &rep, &err);
    CHECK(st == FMB_OK);
    if (st != FMB_OK) {
      char buf[2048];
      fprintf(stderr, "%s: %s\n", fmb_method_name(methods[k]),
              fmb_error_format(&err, buf, sizeof buf));
      continue;
    }
    double worst = 0;
    for (int c = 0; c < 3; c++)
      worst = fmax(worst, fabs(last_theta("sun_m.csv", cols[c]) - ref[c]));
    fprintf(stderr,
            "%s: |y - y_gill(dt 1e-3)| at 3 s = %.2e; %ld steps, %ld rhs, %ld error-test "
            "failures, drift p %.1e L %.1e\n",
            fmb_method_name(methods[k]), worst, rep.steps, rep.rhs_evals, rep.err_test_fails,
            rep.momentum_drift, rep.angmom_drift);
    CHECK(worst < 1e-7);
    CHECK(rep.completed);
    CHECK(rep.steps > 10);
    CHECK(rep.rhs_evals >= rep.steps);
    CHECK(rep.momentum_drift < 1e-6 && rep.angmom_drift < 1e-6);
  }
  fmb_scenario_free(sc);
  TEST_MAIN_END();
}
