/* The user's loop on the public API (src/run/data_health.c, columns.c, with the engine's
 * control buffers and fmb_step): ctrl and ctrl_wrench act as the input callback's forces do,
 * the kinematics after a step are the new state's, the step count's times, columns by name,
 * and the run's step guard and health monitor in fmb_step. */
#include <stdio.h>
#include <string.h>

#include "flexmb/files.h"
#include "flexmb/run.h"
#include "testutil.h"

#define FLEX FLEXMB_SOURCE_DIR "/models/post_impact_flex.yaml"
#define RIGID FLEXMB_SOURCE_DIR "/models/post_impact_rigid.yaml"

static const double cb_tau = 3.0, cb_wrench[6] = {0.5, 0, -1, 0, 2, 0};
static int theta4;

static int const_input(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)state, (void)user;
  tau[theta4] += cb_tau;
  for (int k = 0; k < 6; k++)
    wrench[k] += cb_wrench[k];
  return 0;
}

/* the manipulator's capture configuration (eq. 124), a little moving */
static void initial_state(const fmb_model *m, double *s) {
  static const char *const q[] = {"theta1", "theta2", "theta4", "theta6", "theta7"};
  static const double v[] = {1.0472, 1.5708, -1.0472, -0.5236, 1.9199};
  for (int k = 0; k < 5; k++) {
    int iy = fmb_model_find_coord(m, q[k]);
    s[fmb_model_coord_qidx(m, iy)] = v[k];
    s[fmb_model_nq(m) + iy] = 0.01 * (k + 1);
  }
}

static fmb_data *make_data(const fmb_model *m) {
  fmb_error err;
  fmb_data *d = fmb_data_create(m, NULL, &err);
  CHECK(d != NULL);
  if (d)
    initial_state(m, fmb_data_state(d));
  return d;
}

static int states_equal(const fmb_model *m, const fmb_data *a, const fmb_data *b) {
  return memcmp(fmb_data_state_const(a), fmb_data_state_const(b),
                sizeof(double) * (size_t)fmb_model_nstate(m)) == 0;
}

/* ctrl on theta4 and ctrl_wrench on the base give what the callback's same forces give, bit
 * for bit; with both, the callback's plus ctrl */
static void test_ctrl_as_callback(void) {
  fmb_error err;
  fmb_model *m = fmb_model_load(FLEX, &err);
  CHECK(m != NULL);
  if (!m)
    return;
  theta4 = fmb_model_find_coord(m, "theta4");
  fmb_data *a = make_data(m), *b = make_data(m), *c = make_data(m), *z = make_data(m);
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  fmb_data_set_input(a, const_input, NULL);
  fmb_data_ctrl(b)[theta4] = cb_tau;
  memcpy(fmb_data_ctrl_wrench(b), cb_wrench, sizeof cb_wrench);
  fmb_data_set_input(c, const_input, NULL); /* both: twice the forces */
  fmb_data_ctrl(c)[theta4] = cb_tau;
  memcpy(fmb_data_ctrl_wrench(c), cb_wrench, sizeof cb_wrench);
  for (int k = 0; k < 6; k++)
    CHECK(fmb_data_ctrl_wrench(z)[k] == 0 && fmb_data_ctrl(z)[k] == 0); /* zero at creation */
  for (int k = 0; k < 20; k++) {
    CHECK(fmb_step(m, a, s, 0.01, &err) == FMB_OK);
    CHECK(fmb_step(m, b, s, 0.01, &err) == FMB_OK);
    CHECK(fmb_step(m, c, s, 0.01, &err) == FMB_OK);
    CHECK(fmb_step(m, z, s, 0.01, &err) == FMB_OK);
  }
  CHECK(states_equal(m, a, b));
  CHECK(!states_equal(m, a, c) && !states_equal(m, a, z));
  double v;
  CHECK(fmb_column_value(m, c, "tau_theta4", &v, &err) == FMB_OK && v == 2 * cb_tau);
  CHECK(fmb_column_value(m, b, "tau_theta4", &v, &err) == FMB_OK && v == cb_tau);
  CHECK(fmb_column_value(m, z, "tau_theta4", &v, &err) == FMB_OK && v == 0);
  /* the input work counts ctrl's power as the callback's */
  CHECK(fmb_column_value(m, b, "work_input", &v, &err) == FMB_OK && v != 0);
  /* a force on a coordinate no hinge force acts on is refused, naming it */
  int dx1 = fmb_model_find_coord(m, "x1");
  fmb_data_ctrl(z)[dx1] = 1;
  CHECK(fmb_step(m, z, s, 0.01, &err) == FMB_ERR_INPUT);
  CHECK(strcmp(err.where, "x1") == 0 && strstr(err.msg, "fmb_data_ctrl_wrench") != NULL);
  fmb_stepper_free(s);
  fmb_data_free(a), fmb_data_free(b), fmb_data_free(c), fmb_data_free(z);
  fmb_model_free(m);
}

/* After every step the poses are those of the new state: equal to a fresh data's evaluation
 * at that state. */
static void test_fresh_kinematics(void) {
  fmb_error err;
  fmb_model *m = fmb_model_load(FLEX, &err);
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = make_data(m), *f = fmb_data_create(m, NULL, &err);
  fmb_data_ctrl(d)[fmb_model_find_coord(m, "theta2")] = 20;
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  double worst = 0;
  for (int k = 0; k < 30; k++) {
    CHECK(fmb_step(m, d, s, 0.01, &err) == FMB_OK);
    memcpy(fmb_data_state(f), fmb_data_state_const(d), sizeof(double) * fmb_model_nstate(m));
    fmb_data_set_time(f, fmb_data_time(d));
    fmb_outputs o;
    CHECK(fmb_outputs_eval(m, f, &o, &err) == FMB_OK);
    for (int b = 0; b < fmb_model_nbody(m); b++) {
      double p[3], A[9], pf[3], Af[9];
      fmb_data_body_pose(d, b, p, A);
      fmb_data_body_pose(f, b, pf, Af);
      for (int i = 0; i < 3; i++)
        worst = fmax(worst, fabs(p[i] - pf[i]));
      for (int i = 0; i < 9; i++)
        worst = fmax(worst, fabs(A[i] - Af[i]));
    }
  }
  CHECK(worst == 0);
  fmb_stepper_free(s);
  fmb_data_free(d), fmb_data_free(f);
  fmb_model_free(m);
}

/* Steps of one h end at k h (a run's rule), not at a sum of rounded steps; the count starts
 * again after fmb_data_set_time. */
static void test_step_times(void) {
  fmb_error err;
  fmb_model *m = fmb_model_load(RIGID, &err);
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = make_data(m);
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_RK4, fmb_model_nstate(m));
  double sum = 0;
  int differ = 0;
  for (int k = 1; k <= 100; k++) {
    CHECK(fmb_step(m, d, s, 0.01, &err) == FMB_OK);
    sum += 0.01;
    CHECK(fmb_data_time(d) == k * 0.01);
    differ |= sum != k * 0.01;
  }
  CHECK(differ); /* the rule matters: the sum of the steps drifts off k h */
  fmb_data_set_time(d, 5.0);
  CHECK(fmb_step(m, d, s, 0.1, &err) == FMB_OK && fmb_data_time(d) == 5.0 + 0.1);
  CHECK(fmb_step(m, d, s, 0.1, &err) == FMB_OK && fmb_data_time(d) == 5.0 + 2 * 0.1);
  fmb_stepper_free(s);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* Columns by name: the state, outputs, tips; an unknown name is refused with its neighbour. */
static void test_columns(void) {
  fmb_error err;
  fmb_model *m = fmb_model_load(FLEX, &err);
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = make_data(m);
  double v;
  fmb_outputs o;
  CHECK(fmb_outputs_eval(m, d, &o, &err) == FMB_OK);
  CHECK(fmb_column_value(m, d, "energy_total", &v, &err) == FMB_OK &&
        v == o.energy_kinetic + o.energy_elastic);
  CHECK(fmb_column_value(m, d, "ee_x", &v, &err) == FMB_OK && v == o.ee_pos[0]);
  CHECK(fmb_column_value(m, d, "angmom_z", &v, &err) == FMB_OK && v == o.angmom[2]);
  int th2 = fmb_model_find_coord(m, "theta2");
  CHECK(fmb_column_value(m, d, "theta2", &v, &err) == FMB_OK &&
        v == fmb_data_state(d)[fmb_model_coord_qidx(m, th2)]);
  CHECK(fmb_column_value(m, d, "dtheta2", &v, &err) == FMB_OK &&
        v == fmb_data_state(d)[fmb_model_nq(m) + th2]);
  CHECK(fmb_column_value(m, d, "tip11_y", &v, &err) == FMB_OK &&
        v == fmb_data_tip_deflection(m, d, fmb_model_find_body(m, "B11")));
  /* every column the CLI would write has a value */
  char names[256][FMB_NAME_MAX];
  int n = fmb_csv_columns(m, names, 256), ok = 0;
  for (int c = 0; c < n && c < 256; c++)
    ok += fmb_column_value(m, d, names[c], &v, &err) == FMB_OK;
  CHECK(n > 0 && ok == n);
  CHECK(fmb_column_value(m, d, "tip11y", &v, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "'tip11y'") && strstr(err.msg, "did you mean 'tip11_y'"));
  CHECK(fmb_column_value(m, d, "energy_totl", &v, &err) == FMB_ERR_INPUT &&
        strstr(err.msg, "did you mean 'energy_total'"));
  fmb_data_free(d);
  fmb_model_free(m);
}

/* The step guard: a step of 0.05 s on the 13.5 Hz coupled system is refused before the first
 * step, naming the step, with d untouched; without the guards it is taken. */
static void test_guard(void) {
  fmb_error err;
  fmb_model *m = fmb_model_load(FLEX, &err);
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = make_data(m), *u = make_data(m);
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  fmb_data_set_health(d, NULL);
  double s0 = fmb_data_state(d)[0];
  CHECK(fmb_step(m, d, s, 0.05, &err) == FMB_ERR_INPUT);
  CHECK(strcmp(err.where, "dt") == 0 && strstr(err.msg, "dt = 0.05 s is too large") &&
        strstr(err.msg, "coupled system") && err.time == 0);
  CHECK(fmb_data_time(d) == 0 && fmb_data_state(d)[0] == s0);
  CHECK(fmb_step(m, u, s, 0.05, &err) == FMB_OK); /* unguarded: nothing stops it */
  /* a step the guard passes, then a larger one is judged again */
  CHECK(fmb_step(m, d, s, 0.01, &err) == FMB_OK);
  CHECK(fmb_step(m, d, s, 0.04, &err) == FMB_ERR_INPUT && strcmp(err.where, "dt") == 0);
  fmb_health_report rep;
  CHECK(fmb_data_health(d, &rep) == FMB_OK && rep.linear_rate > 0 && rep.samples == 2);
  CHECK(fmb_data_health(u, &rep) == FMB_ERR_INPUT);
  fmb_stepper_free(s);
  fmb_data_free(d), fmb_data_free(u);
  fmb_model_free(m);
}

/* The monitor: a free-floating system's momentum is checked, not once a wrench acts; a drift
 * beyond the stop is reported with the quantity and the time, d at the state it was found. */
static void test_monitor(void) {
  fmb_error err;
  fmb_model *m = fmb_model_load(FLEX, &err);
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = make_data(m);
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  fmb_data_set_health(d, NULL);
  fmb_data_ctrl(d)[fmb_model_find_coord(m, "theta2")] = 50;
  for (int k = 0; k < 50; k++)
    CHECK(fmb_step(m, d, s, 0.01, &err) == FMB_OK);
  fmb_health_report rep;
  CHECK(fmb_data_health(d, &rep) == FMB_OK);
  CHECK(rep.momentum_checked == 1 && rep.samples == 51 && rep.energy_drift < 1e-6 &&
        rep.max_rotation_per_step > 0);
  fmb_data_ctrl_wrench(d)[5] = 1; /* a torque on the base: momentum is no longer kept */
  CHECK(fmb_step(m, d, s, 0.01, &err) == FMB_OK);
  CHECK(fmb_data_health(d, &rep) == FMB_OK && rep.momentum_checked == 0);
  /* thresholds no integration meets: the first step is a breach */
  fmb_health_options ho;
  fmb_health_options_default(&ho);
  ho.energy_stop = 1e-300;
  fmb_data_set_health(d, &ho);
  double t = fmb_data_time(d);
  CHECK(fmb_step(m, d, s, 0.01, &err) == FMB_ERR_NUMERIC);
  CHECK(strcmp(err.where, "energy") == 0 && strstr(err.msg, "work-energy balance") &&
        fmb_data_time(d) > t && err.time == fmb_data_time(d));
  fmb_data_clear_health(d);
  CHECK(fmb_step(m, d, s, 0.01, &err) == FMB_OK);
  fmb_stepper_free(s);
  fmb_data_free(d);
  fmb_model_free(m);
}

int main(void) {
  RUN_CASE(test_ctrl_as_callback());
  RUN_CASE(test_fresh_kinematics());
  RUN_CASE(test_step_times());
  RUN_CASE(test_columns());
  RUN_CASE(test_guard());
  RUN_CASE(test_monitor());
  TEST_MAIN_END();
}
