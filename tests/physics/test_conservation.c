/* Physics invariants of the whole engine (forward dynamics + Gill): a free-floating system
 * driven by internal torques conserves linear and angular momentum, with a drift that falls
 * as dt^4; with zero torques it conserves energy; with torques the work-energy balance
 * holds. Run on V1 and V2 (conventions §7). */
#include <math.h>
#include <string.h>

#include "flexmb/run.h"
#include "testmodels.h"
#include "testutil.h"

static void drift(fmb_scenario *sc, double dt, double *dp, double *dl) {
  fmb_run_options ro;
  fmb_run_options_default(&ro);
  ro.dt_set = 1;
  ro.dt = dt;
  fmb_run_report rep;
  fmb_error err;
  CHECK(fmb_run_scenario(sc, &ro, NULL, &rep, &err) == FMB_OK);
  CHECK(rep.completed);
  *dp = rep.momentum_drift;
  *dl = rep.angmom_drift;
}

static void test_momentum(const char *scen) {
  fmb_scenario *sc = tm_scenario(scen);
  CHECK(sc != NULL);
  if (!sc)
    return;
  double p1, l1, p2, l2, p3, l3;
  drift(sc, 0.004, &p1, &l1);
  drift(sc, 0.002, &p2, &l2);
  drift(sc, 0.001, &p3, &l3);
  fprintf(stderr,
          "%s momentum drift %.2e %.2e %.2e (ratios %.1f %.1f), angular %.2e %.2e %.2e "
          "(ratios %.1f %.1f)\n",
          scen, p1, p2, p3, p1 / p2, p2 / p3, l1, l2, l3, l1 / l2, l2 / l3);
  CHECK(p1 / p2 > 12 && p2 / p3 > 12); /* fourth order: 16 */
  CHECK(l1 / l2 > 12 && l2 / l3 > 12);
  CHECK(p3 < 1e-9);
  CHECK(l3 < 1e-9);
  fmb_scenario_free(sc);
}

/* Energy and work along a run with fixed steps; returns max relative imbalance. */
static double energy_balance(fmb_scenario *sc, double dt, double tf) {
  const fmb_model *m = sc->model;
  fmb_data *d = fmb_data_create(m, &sc->options, NULL);
  fmb_data_set_input(d, fmb_scenario_inputs, sc);
  memcpy(fmb_data_state(d), sc->state0, sizeof(double) * (size_t)fmb_model_nstate(m));
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  fmb_outputs o;
  fmb_error err;
  fmb_outputs_eval(m, d, &o, &err);
  double e0 = o.energy_kinetic + o.energy_elastic, worst = 0, emax = fabs(e0);
  int n = (int)lround(tf / dt);
  for (int k = 0; k < n; k++) {
    CHECK(fmb_step(m, d, st, dt, &err) == FMB_OK);
    fmb_outputs_eval(m, d, &o, &err);
    double e = o.energy_kinetic + o.energy_elastic;
    emax = fmax(emax, fabs(e));
    worst = fmax(worst, fabs(e - e0 - o.work_input + o.work_damping));
  }
  fmb_stepper_free(st);
  fmb_data_free(d);
  return worst / emax;
}

static void test_energy(void) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V2.yaml");
  CHECK(sc != NULL);
  if (!sc)
    return;
  /* with Table 4 torques: kinetic energy gained equals the work done */
  double wb = energy_balance(sc, 0.002, 20.0);
  fprintf(stderr, "V2 work-energy balance: max |dE - W| / E = %.2e\n", wb);
  CHECK(wb < 1e-10);
  /* zero torques, non-zero initial rates: energy conserved */
  const fmb_model *m = sc->model;
  int ny = fmb_model_ny(m);
  for (int i = 0; i < ny; i++) {
    fmb_signal_free(sc->hinge_input[i]);
    sc->hinge_input[i] = NULL;
  }
  const char *rates[] = {"dalpha1", "dgamma1", "dq2", "dq11", "dtheta1", "dtheta4", "dtheta7"};
  for (int k = 0; k < 7; k++) {
    int iy = fmb_model_find_coord(m, rates[k] + 1);
    CHECK(iy >= 0);
    sc->state0[ny + iy] = 0.005 * (k + 1);
  }
  sc->state0[ny + fmb_model_find_coord(m, "x1")] = 0.002;
  double e1 = energy_balance(sc, 0.004, 20.0), e2 = energy_balance(sc, 0.002, 20.0);
  fprintf(stderr, "V2 free motion: energy drift %.2e (dt 0.004), %.2e (dt 0.002), ratio %.1f\n", e1,
          e2, e1 / e2);
  CHECK(e2 < 1e-10);
  CHECK(e1 / e2 > 12);
  fmb_scenario_free(sc);
}

int main(void) {
  RUN_CASE(test_momentum("models/scenarios/V1.yaml"));
  RUN_CASE(test_momentum("models/scenarios/V2.yaml"));
  RUN_CASE(test_momentum("models/scenarios/V3.yaml"));
  RUN_CASE(test_energy());
  TEST_MAIN_END();
}
