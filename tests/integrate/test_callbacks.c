/* Callbacks that fail (src/engine/forward.c, src/integrate/stepper.c, sundials.c, advance.c):
 * the status and the record of an input, prescribed-motion or right-hand-side callback of the
 * _ex form reach the caller of fmb_forward, fmb_step, fmb_advance and fmb_stepper_advance_ex
 * unchanged, with every method, which stops at once (no retry after the failure); the old
 * callbacks' return value appears in the message; each form replaces the other. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testmodels.h"
#include "testutil.h"

static const fmb_method methods[] = {FMB_METHOD_GILL,       FMB_METHOD_RK4,
                                     FMB_METHOD_CVODE_BDF,  FMB_METHOD_CVODE_ADAMS,
                                     FMB_METHOD_ARKODE_ERK, FMB_METHOD_ARKODE_DIRK};
#define NMETHODS 6

typedef struct {
  double t_fail; /* fail from this time on */
  int calls_failed;
  int fill;  /* 1: fill the record; 0: return the status alone */
  int joint; /* the rate the torque goes on */
} cb_ctx;

static fmb_status input_ex(double t, const double *state, double *tau, double *wrench, void *user,
                           fmb_error *err) {
  (void)state, (void)wrench;
  cb_ctx *c = user;
  tau[c->joint] = 1.0;
  if (t < c->t_fail)
    return FMB_OK;
  c->calls_failed++;
  if (!c->fill)
    return FMB_ERR_IO;
  return fmb_errorf(err, FMB_ERR_INPUT, "controller.c", 42, "gain_table",
                    "gain table exhausted at t = %.3f s", t);
}

static int input_old(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)state, (void)wrench, (void)tau;
  cb_ctx *c = user;
  if (t < c->t_fail)
    return 0;
  c->calls_failed++;
  return 7;
}

static fmb_status presc_ex(double t, const double *state, double *ydd, void *user, fmb_error *err) {
  (void)state, (void)ydd;
  cb_ctx *c = user;
  if (t < c->t_fail)
    return FMB_OK;
  c->calls_failed++;
  return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "", "trajectory lost");
}

/* 1. fmb_forward, fmb_step and fmb_advance with every method: the record, unchanged */
static void test_input_ex(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  if (!m)
    return;
  int ns = fmb_model_nstate(m);
  cb_ctx c = {0.0, 0, 1, fmb_model_find_coord(m, "theta1")};
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  fmb_data_set_input_ex(d, input_ex, &c);
  double *ds = calloc((size_t)ns, sizeof(double));
  fmb_error err;
  CHECK(fmb_forward(m, d, 0.5, fmb_data_state(d), ds, &err) == FMB_ERR_INPUT);
  CHECK(!strcmp(err.file, "controller.c") && err.line == 42 && !strcmp(err.where, "gain_table"));
  CHECK(!strcmp(err.msg, "gain table exhausted at t = 0.500 s") && err.time == 0.5);
  for (int k = 0; k < NMETHODS; k++) {
    fmb_stepper *s = fmb_stepper_create_with(methods[k], ns, NULL, &err);
    CHECK(s != NULL);
    double *s0 = malloc(sizeof(double) * (size_t)ns);
    memcpy(s0, fmb_data_state(d), sizeof(double) * (size_t)ns);
    fmb_data_set_time(d, 0);
    c.t_fail = 0.0105, c.calls_failed = 0;
    fmb_status st = FMB_OK;
    int steps = 0;
    while (st == FMB_OK && steps < 100) {
      st = fmb_step(m, d, s, 0.01, &err);
      steps += st == FMB_OK;
    }
    fprintf(stderr, "%s: stopped after %d steps: %s (t = %g), %d failing calls\n",
            fmb_method_name(methods[k]), steps, err.msg, err.time, c.calls_failed);
    CHECK(st == FMB_ERR_INPUT && err.status == FMB_ERR_INPUT);
    char want[64]; /* the callback's words, nothing appended */
    snprintf(want, sizeof want, "gain table exhausted at t = %.3f s", err.time);
    CHECK(!strcmp(err.msg, want));
    CHECK(!strcmp(err.file, "controller.c") && err.line == 42 && !strcmp(err.where, "gain_table"));
    /* a fixed step fails in the second step; an adaptive method may step past its output time
     * (its dense output), so it may fail in the first */
    int adaptive = FMB_METHOD_IS_SUNDIALS(methods[k]);
    CHECK(err.time >= 0.0105 && err.time <= (adaptive ? 0.03 : 0.02 + 1e-12));
    CHECK(c.calls_failed == 1); /* no retry */
    CHECK(adaptive ? steps <= 1 : steps == 1);
    CHECK(fmb_data_time(d) == 0.01 * steps); /* the last good state kept */
    /* fmb_advance, the same */
    fmb_data_set_time(d, 0);
    memcpy(fmb_data_state(d), s0, sizeof(double) * (size_t)ns);
    fmb_stepper_reset(s);
    c.calls_failed = 0;
    CHECK(fmb_advance(m, d, s, 0.03, &err) == FMB_ERR_INPUT);
    CHECK(!strncmp(err.msg, "gain table exhausted", 20) && c.calls_failed == 1);
    CHECK(fmb_data_time(d) == 0);
    memcpy(fmb_data_state(d), s0, sizeof(double) * (size_t)ns);
    /* without a record of the caller's, the same status */
    fmb_stepper_reset(s);
    CHECK(fmb_advance(m, d, s, 0.03, NULL) == FMB_ERR_INPUT);
    fmb_data_set_time(d, 0);
    memcpy(fmb_data_state(d), s0, sizeof(double) * (size_t)ns);
    fmb_stepper_reset(s);
    st = FMB_OK;
    for (int i = 0; i < 5 && st == FMB_OK; i++)
      st = fmb_step(m, d, s, 0.01, NULL);
    CHECK(st == FMB_ERR_INPUT);
    fmb_data_set_time(d, 0);
    memcpy(fmb_data_state(d), s0, sizeof(double) * (size_t)ns);
    free(s0);
    fmb_stepper_free(s);
  }
  /* a status without words: ours, with that status */
  c.fill = 0, c.t_fail = 0;
  CHECK(fmb_forward(m, d, 0.25, fmb_data_state(d), ds, &err) == FMB_ERR_IO);
  CHECK(err.status == FMB_ERR_IO && strstr(err.msg, "without saying why") != NULL);
  CHECK(!strcmp(err.where, "inputs") && err.time == 0.25);
  free(ds);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* 2. the old callback's code in the message, no retry; the forms replace each other */
static void test_input_old(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  if (!m)
    return;
  int ns = fmb_model_nstate(m);
  cb_ctx c = {0.0105, 0, 1, fmb_model_find_coord(m, "theta1")};
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  fmb_error err;
  for (int k = 0; k < NMETHODS; k++) {
    fmb_data_set_input(d, input_old, &c);
    fmb_stepper *s = fmb_stepper_create_with(methods[k], ns, NULL, &err);
    fmb_data_set_time(d, 0);
    c.calls_failed = 0;
    CHECK(fmb_advance(m, d, s, 0.03, &err) == FMB_ERR_NUMERIC);
    CHECK(strstr(err.msg, "the input callback reported a failure (it returned 7)") != NULL);
    CHECK(c.calls_failed == 1);
    fmb_stepper_free(s);
  }
  /* the _ex form replaces the old one, and back */
  double *ds = calloc((size_t)ns, sizeof(double));
  c.t_fail = 0;
  fmb_data_set_input_ex(d, input_ex, &c);
  CHECK(fmb_forward(m, d, 0, fmb_data_state(d), ds, &err) == FMB_ERR_INPUT);
  fmb_data_set_input(d, input_old, &c);
  CHECK(fmb_forward(m, d, 0, fmb_data_state(d), ds, &err) == FMB_ERR_NUMERIC);
  CHECK(strstr(err.msg, "returned 7") != NULL);
  fmb_data_set_input(d, NULL, NULL);
  CHECK(fmb_forward(m, d, 0, fmb_data_state(d), ds, &err) == FMB_OK);
  free(ds);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* 3. the prescribed-motion callback's record, from fmb_forward and an adaptive fmb_advance */
static void test_prescribe_ex(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  if (!m)
    return;
  int ns = fmb_model_nstate(m);
  cb_ctx c = {0.0, 0, 1, 0};
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  CHECK(fmb_data_set_prescribed(d, fmb_model_find_coord(m, "theta2"), 1) == FMB_OK);
  fmb_data_set_prescribe_ex(d, presc_ex, &c);
  double *ds = calloc((size_t)ns, sizeof(double));
  fmb_error err;
  CHECK(fmb_forward(m, d, 0.125, fmb_data_state(d), ds, &err) == FMB_ERR_NUMERIC);
  CHECK(!strcmp(err.msg, "trajectory lost") && !strcmp(err.where, "prescribed"));
  CHECK(err.time == 0.125);
  /* FMB_ERR_NUMERIC from a callback is not retried either */
  fmb_stepper *s = fmb_stepper_create_with(FMB_METHOD_CVODE_BDF, ns, NULL, &err);
  c.t_fail = 0.0105, c.calls_failed = 0;
  CHECK(fmb_advance(m, d, s, 0.03, &err) == FMB_ERR_NUMERIC);
  CHECK(!strcmp(err.msg, "trajectory lost") && c.calls_failed == 1);
  fmb_stepper_free(s);
  free(ds);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* 4. a generic right-hand side with a record: fmb_stepper_advance_ex */
typedef struct {
  double t_fail;
  int calls_failed, fill;
} rhs_ctx;
static int rhs_ex(double t, const double *y, double *ydot, void *user, fmb_error *err) {
  rhs_ctx *c = user;
  ydot[0] = y[1], ydot[1] = -y[0];
  if (t < c->t_fail)
    return 0;
  c->calls_failed++;
  if (!c->fill)
    return 1; /* recoverable, as for fmb_rhs_fn */
  fmb_errorf(err, FMB_ERR_IO, "plant.log", 3, "plant", "sensor link down");
  return 1;
}

static void test_stepper_ex(void) {
  for (int k = 0; k < NMETHODS; k++) {
    fmb_error err;
    fmb_stepper *s = fmb_stepper_create_with(methods[k], 2, NULL, &err);
    double y[2] = {1, 0};
    rhs_ctx c = {0.5, 0, 1};
    CHECK(fmb_stepper_advance_ex(s, rhs_ex, &c, 0, 0.25, y, &err) == FMB_OK);
    CHECK(fabs(y[0] - cos(0.25)) < 1e-5);
    double y1[2] = {y[0], y[1]};
    CHECK(fmb_stepper_advance_ex(s, rhs_ex, &c, 0.25, 1.0, y, &err) == FMB_ERR_IO);
    CHECK(!strcmp(err.msg, "sensor link down") && !strcmp(err.file, "plant.log"));
    CHECK(err.line == 3 && !strcmp(err.where, "plant") && err.time >= 0.5 && err.time <= 1.0);
    CHECK(c.calls_failed == 1);               /* a failure with words is unrecoverable */
    CHECK(y[0] == y1[0] && y[1] == y1[1]);    /* y unchanged on failure */
    if (methods[k] == FMB_METHOD_CVODE_BDF) { /* without words, recoverable: CVODE retries */
      c.fill = 0, c.calls_failed = 0;
      CHECK(fmb_stepper_advance_ex(s, rhs_ex, &c, 0.25, 1.0, y, &err) == FMB_ERR_NUMERIC);
      CHECK(c.calls_failed > 1 && strstr(err.msg, "gave up") != NULL);
    }
    fmb_stepper_free(s);
  }
}

/* 5. constructors say why */
static void test_constructors(void) {
  fmb_error err;
  CHECK(fmb_stepper_create_with((fmb_method)99, 3, NULL, &err) == NULL);
  CHECK(err.status == FMB_ERR_INPUT && strstr(err.msg, "unknown integration method") != NULL);
  CHECK(fmb_stepper_create_with(FMB_METHOD_GILL, 0, NULL, &err) == NULL);
  CHECK(err.status == FMB_ERR_INPUT && !strcmp(err.where, "n"));
  CHECK(fmb_stepper_create(FMB_METHOD_GILL, 0) == NULL);
}

int main(void) {
  RUN_CASE(test_input_ex());
  RUN_CASE(test_input_old());
  RUN_CASE(test_prescribe_ex());
  RUN_CASE(test_stepper_ex());
  RUN_CASE(test_constructors());
  TEST_MAIN_END();
}
