/* fmb_advance (src/integrate/advance.c): every adaptive method on a shipped flexible model
 * (V3) agrees with a fixed-step Gill reference; Gill through fmb_advance is the run
 * driver's fmb_step bit for bit; the guards (Euler-angle band, non-finite state, a failed
 * advance leaves the last good state in d); restarts after an impact, a changed input or
 * another fmb_data equal a fresh stepper. */
#include <math.h>
#include <string.h>

#include "testmodels.h"
#include "testutil.h"

static const fmb_method adaptive[4] = {FMB_METHOD_CVODE_BDF, FMB_METHOD_CVODE_ADAMS,
                                       FMB_METHOD_ARKODE_ERK, FMB_METHOD_ARKODE_DIRK};

static fmb_data *scenario_data(const fmb_scenario *sc) {
  const fmb_model *m = sc->model;
  fmb_data *d = fmb_data_create(m, &sc->options, NULL);
  CHECK(d != NULL);
  if (!d)
    return NULL;
  fmb_data_set_input(d, fmb_scenario_inputs, (void *)sc);
  memcpy(fmb_data_state(d), sc->state0, sizeof(double) * (size_t)fmb_model_nstate(m));
  fmb_data_set_time(d, 0);
  return d;
}

static fmb_stepper *make(fmb_method meth, int n, double rtol) {
  fmb_stepper_options o;
  fmb_stepper_options_default(&o);
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  fmb_error err;
  fmb_stepper *s = fmb_stepper_create_with(meth, n, &o, &err);
  CHECK(s != NULL);
  return s;
}

static void print_error(const char *what, const fmb_error *err) {
  char buf[2048];
  fprintf(stderr, "%s: %s\n", what, fmb_error_format(err, buf, sizeof buf));
}

/* V3 to 1 s: Gill at dt 1e-3 (its own error there is below 1e-11 rad, test_convergence)
 * against each adaptive method at rtol 1e-10, output every 0.1 s. */
static void test_against_gill(void) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V3.yaml");
  CHECK(sc != NULL);
  if (!sc)
    return;
  const fmb_model *m = sc->model;
  int ny = fmb_model_ny(m), ns = fmb_model_nstate(m);
  fmb_data *ref = scenario_data(sc);
  fmb_stepper *gill = fmb_stepper_create(FMB_METHOD_GILL, ns);
  fmb_error err;
  for (int k = 0; k < 1000; k++)
    CHECK(fmb_step(m, ref, gill, 1e-3, &err) == FMB_OK);
  const double *yr = fmb_data_state_const(ref);
  for (int k = 0; k < 4; k++) {
    fmb_data *d = scenario_data(sc);
    fmb_stepper *s = make(adaptive[k], ns, 1e-10);
    fmb_status st = FMB_OK;
    for (int i = 1; i <= 10 && st == FMB_OK; i++)
      st = fmb_advance(m, d, s, 0.1 * i, &err);
    CHECK(st == FMB_OK);
    if (st != FMB_OK)
      print_error(fmb_method_name(adaptive[k]), &err);
    CHECK(fmb_data_time(d) == 1.0);
    double worst = 0;
    const double *y = fmb_data_state_const(d);
    for (int i = 0; i < 2 * ny; i++)
      worst = fmax(worst, fabs(y[i] - yr[i]));
    fmb_stepper_stats ss;
    fmb_stepper_get_stats(s, &ss);
    fprintf(stderr, "%-12s V3 at 1 s: max |state - Gill(dt 1e-3)| = %.2e; %ld steps, %ld rhs\n",
            fmb_method_name(adaptive[k]), worst, ss.steps, ss.rhs_evals);
    CHECK(worst < 1e-7);
    CHECK(ss.steps > 10 && ss.rhs_evals > ss.steps && ss.restarts == 0);
    fmb_stepper_free(s);
    fmb_data_free(d);
  }
  fmb_stepper_free(gill);
  fmb_data_free(ref);
  fmb_scenario_free(sc);
}

/* Gill and RK4: fmb_advance(t_next) is the run driver's step (fmb_step of t_next - t, then
 * the time set to t_next), bit for bit; with max_step it is fmb_step's equal steps. */
static void test_fixed_bitwise(void) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V1.yaml");
  CHECK(sc != NULL);
  if (!sc)
    return;
  const fmb_model *m = sc->model;
  int ns = fmb_model_nstate(m);
  size_t sz = sizeof(double) * (size_t)ns;
  const fmb_method fixed[2] = {FMB_METHOD_GILL, FMB_METHOD_RK4};
  for (int k = 0; k < 2; k++) {
    fmb_data *a = scenario_data(sc), *b = scenario_data(sc);
    fmb_stepper *sa = fmb_stepper_create(fixed[k], ns), *sb = fmb_stepper_create(fixed[k], ns);
    fmb_error err;
    for (int i = 1; i <= 100; i++) {
      double t_next = 0.01 * i;
      CHECK(fmb_step(m, a, sa, t_next - fmb_data_time(a), &err) == FMB_OK);
      fmb_data_set_time(a, t_next);
      CHECK(fmb_advance(m, b, sb, t_next, &err) == FMB_OK);
    }
    CHECK(memcmp(fmb_data_state(a), fmb_data_state(b), sz) == 0);
    CHECK(fmb_data_time(a) == fmb_data_time(b));
    /* dyadic times, so that t + i h is exact: 4 steps of 2^-6 s either way */
    fmb_stepper_options o;
    fmb_stepper_options_default(&o);
    o.max_step = 0.015625;
    fmb_stepper *sc4 = fmb_stepper_create_with(fixed[k], ns, &o, &err);
    for (int i = 0; i < 8; i++) {
      for (int j = 0; j < 4; j++)
        CHECK(fmb_step(m, a, sa, 0.015625, &err) == FMB_OK);
      CHECK(fmb_advance(m, b, sc4, fmb_data_time(b) + 0.0625, &err) == FMB_OK);
    }
    CHECK(memcmp(fmb_data_state(a), fmb_data_state(b), sz) == 0);
    fmb_stepper_stats st;
    fmb_stepper_get_stats(sc4, &st);
    CHECK(st.steps == 32 && st.rhs_evals == 128 && st.last_step == 0.015625);
    fmb_stepper_free(sc4);
    fmb_stepper_free(sa);
    fmb_stepper_free(sb);
    fmb_data_free(a);
    fmb_data_free(b);
  }
  fmb_scenario_free(sc);
}

/* d keeps its time and state when an advance fails */
typedef struct {
  double t;
  double *state;
  int n;
} snapshot;

static void take(snapshot *s, const fmb_data *d, int n) {
  s->t = fmb_data_time(d);
  s->n = n;
  memcpy(s->state, fmb_data_state_const(d), sizeof(double) * (size_t)n);
}

static int unchanged(const snapshot *s, const fmb_data *d) {
  return fmb_data_time(d) == s->t &&
         memcmp(s->state, fmb_data_state_const(d), sizeof(double) * (size_t)s->n) == 0;
}

/* the scenario's inputs, then a non-finite torque on H5 from t = 0.35 s */
static int failing_inputs(double t, const double *state, double *tau, double *wrench, void *u) {
  const fmb_scenario *sc = u;
  int rc = fmb_scenario_inputs(t, state, tau, wrench, u);
  if (t > 0.35)
    tau[fmb_model_find_coord(sc->model, "theta2")] = NAN;
  return rc;
}

/* a torque so large that its power overflows while the motion stays finite */
static int huge_torque(double t, const double *state, double *tau, double *wrench, void *u) {
  const fmb_scenario *sc = u;
  (void)t, (void)state, (void)wrench;
  tau[fmb_model_find_coord(sc->model, "theta1")] = 1e300;
  return 0;
}

/* fmb_forward checks the coordinates and rates it is given, not the work accumulators: a
 * step of 1e-290 s under 1e300 N m leaves rates near 1e10 rad/s but an infinite input work,
 * which fmb_advance and fmb_step refuse, keeping the last good state. */
static void test_finite_output(void) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V1.yaml");
  CHECK(sc != NULL);
  if (!sc)
    return;
  const fmb_model *m = sc->model;
  int ns = fmb_model_nstate(m);
  fmb_data *d = scenario_data(sc);
  fmb_data_set_input(d, huge_torque, sc);
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_GILL, ns);
  double saved[256];
  snapshot snap = {0, saved, 0};
  take(&snap, d, ns);
  fmb_error err;
  CHECK(fmb_advance(m, d, s, 1e-290, &err) == FMB_ERR_NUMERIC);
  CHECK(!strcmp(err.where, "work_input") && strstr(err.msg, "non-finite state") != NULL);
  CHECK(unchanged(&snap, d));
  CHECK(fmb_step(m, d, s, 1e-290, &err) == FMB_ERR_NUMERIC);
  CHECK(!strcmp(err.where, "work_input") && strstr(err.msg, "non-finite state") != NULL);
  CHECK(unchanged(&snap, d));
  fmb_stepper_free(s);
  fmb_data_free(d);
  fmb_scenario_free(sc);
}

static void test_guards(void) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V1.yaml");
  CHECK(sc != NULL);
  if (!sc)
    return;
  const fmb_model *m = sc->model;
  int ny = fmb_model_ny(m), ns = fmb_model_nstate(m);
  int ib = fmb_model_find_coord(m, "beta1");
  double saved[256];
  snapshot snap = {0, saved, 0};
  CHECK(ns <= 256);
  const fmb_method methods[3] = {FMB_METHOD_GILL, FMB_METHOD_CVODE_BDF, FMB_METHOD_ARKODE_ERK};
  for (int k = 0; k < 3; k++) {
    const char *name = fmb_method_name(methods[k]);
    fmb_error err;
    /* the base tumbles through beta = pi/2: Gill's step of 0.1 s jumps over the band where
     * fmb_forward stops (its stages stay outside it), the adaptive methods run into it */
    fmb_data *d = scenario_data(sc);
    fmb_stepper *s = fmb_stepper_create(methods[k], ns);
    fmb_data_state(d)[ib] = M_PI / 2 - 0.02;
    fmb_data_state(d)[ny + ib] = 1.0;
    take(&snap, d, ns);
    CHECK(fmb_advance(m, d, s, 0.1, &err) == FMB_ERR_NUMERIC);
    CHECK(strstr(err.msg, "Euler-angle singularity") != NULL && !strcmp(err.where, "H1"));
    CHECK(isfinite(err.time) && err.time > 0 && err.time <= 0.1);
    if (methods[k] != FMB_METHOD_GILL)
      CHECK(strstr(err.msg, "gave up") != NULL);
    CHECK(unchanged(&snap, d));
    /* at a loose tolerance CVODE's own steps jump over the band too (free tumbling, no
     * torque, from 1.27 to 2.27 rad in one advance, SUNDIALS 6.4): the check between
     * outputs stops it */
    if (methods[k] == FMB_METHOD_CVODE_BDF) {
      fmb_stepper_options o;
      fmb_stepper_options_default(&o);
      o.rtol = o.atol = 1e-2;
      fmb_stepper *loose = fmb_stepper_create_with(methods[k], ns, &o, &err);
      fmb_data_state(d)[ib] = M_PI / 2 - 0.3;
      fmb_data_set_input(d, NULL, NULL);
      take(&snap, d, ns);
      CHECK(fmb_advance(m, d, loose, 1.0, &err) == FMB_ERR_NUMERIC);
      CHECK(strstr(err.msg, "through +-pi/2") != NULL && err.time == 1.0);
      CHECK(unchanged(&snap, d));
      fmb_stepper_free(loose);
    }
    /* a non-finite state */
    fmb_data_state(d)[ib] = 0;
    fmb_data_state(d)[ny + 3] = NAN;
    take(&snap, d, ns);
    CHECK(fmb_advance(m, d, s, 0.1, &err) == FMB_ERR_NUMERIC);
    CHECK(strstr(err.msg, "non-finite") != NULL);
    CHECK(unchanged(&snap, d));
    fmb_data_free(d);
    /* a failure after some outputs: d keeps the last output's state. (A right-hand side
     * that fails for every state past a time lets CVODE creep up to that time in ever
     * smaller steps, a million of them by default: max_steps keeps the test short.) */
    fmb_stepper_free(s);
    fmb_stepper_options o;
    fmb_stepper_options_default(&o);
    o.max_steps = 2000;
    s = fmb_stepper_create_with(methods[k], ns, &o, &err);
    d = scenario_data(sc);
    fmb_data_set_input(d, failing_inputs, sc);
    fmb_status st = FMB_OK;
    int i = 1;
    for (; i <= 10 && st == FMB_OK; i++) {
      take(&snap, d, ns);
      st = fmb_advance(m, d, s, 0.1 * i, &err);
    }
    CHECK(st == FMB_ERR_NUMERIC && i - 1 == 4);
    CHECK(unchanged(&snap, d) && snap.t == 0.30000000000000004);
    CHECK(strstr(err.msg, "non-finite hinge torque") != NULL && !strcmp(err.where, "theta2"));
    CHECK(err.time > 0.35 && err.time < 0.4);
    if (methods[k] != FMB_METHOD_GILL)
      CHECK(strstr(err.msg, "gave up") != NULL);
    fprintf(stderr, "%s: ", name);
    print_error("failure kept", &err);
    /* past the stop time, a stepper of another size */
    fmb_stepper_options_default(&o);
    o.t_stop = 0.5;
    fmb_stepper *t = fmb_stepper_create_with(methods[k], ns, &o, &err);
    CHECK(fmb_advance(m, d, t, 0.6, &err) == FMB_ERR_INPUT && !strcmp(err.where, "t_stop"));
    fmb_stepper *w = fmb_stepper_create(methods[k], ns - 1);
    CHECK(fmb_advance(m, d, w, 0.4, &err) == FMB_ERR_INPUT);
    CHECK(unchanged(&snap, d));
    fmb_stepper_free(w);
    fmb_stepper_free(t);
    fmb_stepper_free(s);
    fmb_data_free(d);
  }
  fmb_scenario_free(sc);
}

/* a torque on theta1 of 5 N m from the moment it is switched on */
static int extra_torque(double t, const double *state, double *tau, double *wrench, void *u) {
  const fmb_scenario *sc = u;
  int rc = fmb_scenario_inputs(t, state, tau, wrench, u);
  tau[fmb_model_find_coord(sc->model, "theta1")] += 5.0;
  return rc;
}

/* d at t with state y, a fresh stepper, advanced to t_out: the state reached */
static void fresh_advance(const fmb_scenario *sc, fmb_method meth, fmb_input_fn in, double t,
                          const double *y, double t_out, double *out) {
  const fmb_model *m = sc->model;
  int ns = fmb_model_nstate(m);
  fmb_data *d = scenario_data(sc);
  fmb_data_set_input(d, in, (void *)sc);
  memcpy(fmb_data_state(d), y, sizeof(double) * (size_t)ns);
  fmb_data_set_time(d, t);
  fmb_stepper *s = make(meth, ns, 1e-9);
  fmb_error err;
  CHECK(fmb_advance(m, d, s, t_out, &err) == FMB_OK);
  memcpy(out, fmb_data_state(d), sizeof(double) * (size_t)ns);
  fmb_stepper_free(s);
  fmb_data_free(d);
}

static void test_restarts(void) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V3.yaml");
  CHECK(sc != NULL);
  if (!sc)
    return;
  const fmb_model *m = sc->model;
  int ny = fmb_model_ny(m), ns = fmb_model_nstate(m);
  size_t sz = sizeof(double) * (size_t)ns;
  int it = fmb_model_find_coord(m, "theta1");
  double y0[256], fresh[256];
  CHECK(ns <= 256);
  for (int k = 0; k < 4; k++) {
    fmb_method meth = adaptive[k];
    fmb_data *d = scenario_data(sc);
    fmb_stepper *s = make(meth, ns, 1e-9);
    fmb_error err;
    CHECK(fmb_advance(m, d, s, 0.5, &err) == FMB_OK);
    /* an impact: the joint rate jumps; the stepper sees it by itself */
    fmb_data_state(d)[ny + it] += 0.1;
    memcpy(y0, fmb_data_state(d), sz);
    CHECK(fmb_advance(m, d, s, 1.0, &err) == FMB_OK);
    fresh_advance(sc, meth, fmb_scenario_inputs, 0.5, y0, 1.0, fresh);
    CHECK(memcmp(fmb_data_state(d), fresh, sz) == 0);
    /* the input switches behind the same d: only a reset tells the stepper */
    fmb_data_set_input(d, extra_torque, sc);
    memcpy(y0, fmb_data_state(d), sz);
    fmb_stepper_reset(s);
    CHECK(fmb_advance(m, d, s, 1.5, &err) == FMB_OK);
    fresh_advance(sc, meth, extra_torque, 1.0, y0, 1.5, fresh);
    CHECK(memcmp(fmb_data_state(d), fresh, sz) == 0);
    /* the same stepper on another fmb_data at the same time and state: a restart */
    fmb_data *e = scenario_data(sc);
    memcpy(fmb_data_state(e), fmb_data_state(d), sz);
    fmb_data_set_time(e, 1.5);
    memcpy(y0, fmb_data_state(e), sz);
    CHECK(fmb_advance(m, e, s, 2.0, &err) == FMB_OK);
    fresh_advance(sc, meth, fmb_scenario_inputs, 1.5, y0, 2.0, fresh);
    CHECK(memcmp(fmb_data_state(e), fresh, sz) == 0);
    fmb_stepper_stats st;
    fmb_stepper_get_stats(s, &st);
    CHECK(st.restarts == 3);
    /* fmb_step on an adaptive stepper is fmb_advance to t + h */
    fmb_stepper *s2 = make(meth, ns, 1e-9);
    fmb_data *f = scenario_data(sc);
    memcpy(fmb_data_state(f), fmb_data_state(e), sz);
    fmb_data_set_time(f, 2.0);
    memcpy(y0, fmb_data_state(f), sz);
    CHECK(fmb_step(m, f, s2, 0.25, &err) == FMB_OK);
    CHECK(fmb_data_time(f) == 2.25);
    fresh_advance(sc, meth, fmb_scenario_inputs, 2.0, y0, 2.25, fresh);
    CHECK(memcmp(fmb_data_state(f), fresh, sz) == 0);
    fmb_stepper_free(s2);
    fmb_data_free(f);
    fmb_data_free(e);
    fmb_stepper_free(s);
    fmb_data_free(d);
  }
  fmb_scenario_free(sc);
}

int main(void) {
  RUN_CASE(test_against_gill());
  RUN_CASE(test_fixed_bitwise());
  RUN_CASE(test_guards());
  RUN_CASE(test_finite_output());
  RUN_CASE(test_restarts());
  TEST_MAIN_END();
}
