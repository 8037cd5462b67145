/* What a user's loop pays for the run's guards: fmb_step on a shipped scenario's model, state
 * and inputs, without and with fmb_data_set_health (the step guard and the health monitor),
 * best of a few repetitions of the same steps (a figure, not a test):
 *
 *   flexmb_bench_step models/scenarios/V2.yaml models/scenarios/berthing_fast.yaml
 *
 * Public API only. Built with -DBENCH_NO_HEALTH it times the plain step alone (for a
 * library without the guards). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "flexmb/run.h"

#define REPEAT 5

/* seconds per step of nsteps steps from the scenario's state (health: the guards on) */
static double time_steps(const fmb_scenario *sc, long nsteps, int health, fmb_error *err) {
  const fmb_model *m = sc->model;
  double best = 1e300;
  for (int r = 0; r < REPEAT; r++) {
    fmb_data *d = fmb_data_create(m, &sc->options, err);
    fmb_stepper *s = fmb_stepper_create(sc->method, fmb_model_nstate(m));
    if (!d || !s) {
      fmb_data_free(d);
      fmb_stepper_free(s);
      return -1;
    }
    memcpy(fmb_data_state(d), sc->state0, sizeof(double) * (size_t)fmb_model_nstate(m));
    fmb_data_set_input(d, fmb_scenario_inputs, (void *)sc);
#ifndef BENCH_NO_HEALTH
    if (health)
      fmb_data_set_health(d, NULL);
#else
    (void)health;
#endif
    fmb_status st = FMB_OK;
    double t0 = fmb_now_s();
    for (long k = 0; k < nsteps && st == FMB_OK; k++)
      st = fmb_step(m, d, s, sc->dt, err);
    double t = (fmb_now_s() - t0) / (double)nsteps;
    fmb_data_free(d);
    fmb_stepper_free(s);
    if (st != FMB_OK)
      return -1;
    if (t < best)
      best = t;
  }
  return best;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s SCENARIO.yaml...\n", argv[0]);
    return 2;
  }
  printf("%-28s %8s %12s %12s %9s\n", "scenario", "steps", "step (us)", "guarded (us)", "cost");
  for (int a = 1; a < argc; a++) {
    fmb_error err;
    char msg[2048];
    fmb_scenario *sc = fmb_scenario_load(argv[a], &err);
    if (!sc) {
      fprintf(stderr, "%s\n", fmb_error_format(&err, msg, sizeof msg));
      return 2;
    }
    long nsteps = (long)(sc->t_final / sc->dt);
    if (nsteps > 2000)
      nsteps = 2000;
    double plain = time_steps(sc, nsteps, 0, &err);
#ifndef BENCH_NO_HEALTH
    double guarded = plain >= 0 ? time_steps(sc, nsteps, 1, &err) : -1;
#else
    double guarded = plain;
#endif
    if (plain < 0 || guarded < 0) {
      fprintf(stderr, "%s\n", fmb_error_format(&err, msg, sizeof msg));
      fmb_scenario_free(sc);
      return 3;
    }
    const char *base = strrchr(argv[a], '/');
    printf("%-28s %8ld %12.2f %12.2f %8.1f%%\n", base ? base + 1 : argv[a], nsteps, 1e6 * plain,
           1e6 * guarded, 100.0 * (guarded - plain) / plain);
    fmb_scenario_free(sc);
  }
  return 0;
}
