/* The linearized motion's fastest rate (src/run/linear_rate.c) against an independent
 * computation: on a flexible model with no inputs, the Jacobian's largest |lambda| is the
 * coupled system's highest vibration frequency, which stability_guard.c finds from the
 * generalized eigenproblem K x = omega^2 Z x (LAPACK dsygv on the mass matrix). */
#include <math.h>
#include <stdio.h>

#include "flexmb/files.h"
#include "run/linear_rate.h"
#include "run/stability_guard.h"
#include "testutil.h"

static void coupled_vibration(const char *scenario) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/scenarios/%s", FLEXMB_SOURCE_DIR, scenario);
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load(path, &err);
  CHECK(sc != NULL);
  if (!sc)
    return;
  fmb_data *d = fmb_data_create(sc->model, &sc->options, &err);
  double rate = 0, omega = 0;
  CHECK(fmb_linear_rate_max(sc->model, d, 0.0, sc->state0, &rate, &err) == FMB_OK);
  CHECK(fmbi_coupled_omega_max(sc->model, &sc->options, sc->state0, &omega, &err) == FMB_OK);
  printf("%s: linearized |lambda|max = %.6f 1/s, coupled omega max = %.6f rad/s\n", scenario, rate,
         omega);
  /* the two differ by the finite differences, the light modal damping and the rates */
  CHECK(omega > 0 && fabs(rate - omega) < 1e-5 * omega);
  fmb_data_free(d);
  fmb_scenario_free(sc);
}

int main(void) {
  RUN_CASE(coupled_vibration("V3.yaml"));
  RUN_CASE(coupled_vibration("V3_5modes.yaml"));
  TEST_MAIN_END();
}
