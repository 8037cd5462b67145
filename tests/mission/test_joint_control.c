/* Joint and base control (src/mission/joint_control.c) and the loop's prescriptions and locks
 * (src/mission/mission.c): computed torque realizes the commanded joint accelerations on the full
 * flexible free-floating model, torque limits clamp, the attitude hold opposes the error,
 * a lock of a moving joint conserves momentum, held coordinates stay put. */
#include <math.h>
#include <string.h>

#include "flexmb/mission.h"
#include "testmodels.h"
#include "testutil.h"

static double g_tau[64];
static int g_ny;
static int apply(double t, const double *s, double *tau, double *w, void *u) {
  (void)t, (void)s, (void)w, (void)u;
  for (int i = 0; i < g_ny; i++)
    tau[i] += g_tau[i];
  return 0;
}

/* The hinge's effort is the default torque limit: joints whose hinge has an effort of 0.5 N m
 * are clamped to it when the caller sets no limit (NULL or INFINITY, a mission file without
 * torque_limit), and the caller's limit wins when it sets one; a joint without an effort is
 * not clamped. */
static void test_effort_default(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/post_impact_flex.yaml", FLEXMB_SOURCE_DIR);
  fmb_error err;
  fmb_model_spec *sp = fmb_model_spec_load(path, &err);
  CHECK(sp != NULL);
  if (!sp)
    return;
  fmb_model *m0 = fmb_model_compile(sp, &err);
  for (int j = 0; j < sp->n_hinges; j++)
    if (!strncmp(sp->hinges[j].coord[0], "theta", 5) && strcmp(sp->hinges[j].coord[0], "theta7"))
      sp->hinges[j].effort = 0.5; /* theta1..theta6; theta7 has none */
  fmb_model *m = fmb_model_compile(sp, &err);
  fmb_model_spec_free(sp);
  CHECK(m && m0);
  if (!m || !m0)
    return;
  int ny = fmb_model_ny(m), iy[7];
  for (int k = 0; k < 7; k++) {
    char nm[16];
    snprintf(nm, sizeof nm, "theta%d", k + 1);
    iy[k] = fmb_model_find_coord(m, nm);
  }
  fmb_joint_ctrl *jc = fmb_joint_ctrl_create(m, NULL, 7, iy, &err);
  fmb_joint_ctrl *jc0 = fmb_joint_ctrl_create(m0, NULL, 7, iy, &err);
  double s[128] = {0}, q_d[7], qd_d[7], qdd_d[7], kp[7], kd[7], none[7], mine[7];
  tm_random_state(m, s, 0.5, 0.2);
  for (int k = 0; k < 7; k++) {
    q_d[k] = s[iy[k]] + 0.3, qd_d[k] = 0, qdd_d[k] = 1.0;
    kp[k] = 400, kd[k] = 40, none[k] = INFINITY, mine[k] = 1e6;
  }
  double free0[7], t_null[7], t_inf[7], t_mine[7];
  CHECK(fmb_joint_ctrl_torque(jc0, 0, s, q_d, qd_d, qdd_d, kp, kd, NULL, NULL, free0, &err) ==
        FMB_OK);
  CHECK(fmb_joint_ctrl_torque(jc, 0, s, q_d, qd_d, qdd_d, kp, kd, NULL, NULL, t_null, &err) ==
        FMB_OK);
  CHECK(fmb_joint_ctrl_torque(jc, 0, s, q_d, qd_d, qdd_d, kp, kd, none, NULL, t_inf, &err) ==
        FMB_OK);
  CHECK(fmb_joint_ctrl_torque(jc, 0, s, q_d, qd_d, qdd_d, kp, kd, mine, NULL, t_mine, &err) ==
        FMB_OK);
  int clamped = 0;
  for (int k = 0; k < 7; k++) {
    double want = k < 6 ? fmax(-0.5, fmin(0.5, free0[k])) : free0[k];
    clamped += k < 6 && fabs(free0[k]) > 0.5;
    CHECK(t_null[k] == want && t_inf[k] == want);
    CHECK(t_mine[k] == free0[k]); /* the caller's limit (1e6) wins over the effort */
  }
  CHECK(clamped >= 3); /* the commanded motion needs more than 0.5 N m on most joints */
  (void)ny;
  fmb_joint_ctrl_free(jc);
  fmb_joint_ctrl_free(jc0);
  fmb_model_free(m);
  fmb_model_free(m0);
}

int main(void) {
  RUN_CASE(test_effort_default());
  fmb_model *m = tm_load("models/post_impact_flex.yaml");
  CHECK(m != NULL);
  if (!m)
    TEST_MAIN_END();
  int ny = fmb_model_ny(m), ns = fmb_model_nstate(m), iy[7];
  g_ny = ny;
  for (int k = 0; k < 7; k++) {
    char nm[16];
    snprintf(nm, sizeof nm, "theta%d", k + 1);
    iy[k] = fmb_model_find_coord(m, nm);
  }
  fmb_error err;
  fmb_joint_ctrl *jc = fmb_joint_ctrl_create(m, NULL, 7, iy, &err);
  CHECK(jc != NULL);
  double *s = calloc((size_t)ns, sizeof(double)), *ds = calloc((size_t)ns, sizeof(double));
  tm_random_state(m, s, 0.5, 0.2);
  double qd[7], qdd[7], qdd_d[7], kp[7], kd[7], lim[7], tau[7];
  for (int k = 0; k < 7; k++) {
    qd[k] = s[iy[k]] + 0.1 * tm_rand();
    qdd[k] = s[ny + iy[k]] + 0.1 * tm_rand();
    qdd_d[k] = 0.3 * tm_rand();
    kp[k] = 400, kd[k] = 40, lim[k] = INFINITY;
  }
  double w6[6] = {0, 0, 0, 1, -2, 3};
  CHECK(fmb_joint_ctrl_torque(jc, 0, s, qd, qdd, qdd_d, kp, kd, lim, w6, tau, &err) == FMB_OK);
  /* apply them (and the same base torque) in a free forward: the joints accelerate as
   * commanded, a = qdd_d + kd (qd_d - qd) + kp (q_d - q) */
  fmb_data *d = fmb_data_create(m, NULL, &err);
  memset(g_tau, 0, sizeof g_tau);
  for (int k = 0; k < 7; k++)
    g_tau[iy[k]] = tau[k];
  fmb_data_set_input(d, apply, NULL);
  double w0[6] = {0}; /* no base wrench: the free forward below applies none */
  CHECK(fmb_joint_ctrl_torque(jc, 0, s, qd, qdd, qdd_d, kp, kd, lim, w0, tau, &err) == FMB_OK);
  for (int k = 0; k < 7; k++)
    g_tau[iy[k]] = tau[k];
  CHECK(fmb_forward(m, d, 0, s, ds, &err) == FMB_OK);
  double e = 0;
  for (int k = 0; k < 7; k++) {
    int i = iy[k];
    double a = qdd_d[k] + kd[k] * (qdd[k] - s[ny + i]) + kp[k] * (qd[k] - s[i]);
    e = fmax(e, fabs(ds[ny + i] - a) / (1 + fabs(a)));
  }
  CHECK(e < 1e-9);
  /* limits clamp */
  for (int k = 0; k < 7; k++)
    lim[k] = 0.5;
  CHECK(fmb_joint_ctrl_torque(jc, 0, s, qd, qdd, qdd_d, kp, kd, lim, w6, tau, &err) == FMB_OK);
  for (int k = 0; k < 7; k++)
    CHECK(fabs(tau[k]) <= 0.5);
  fmb_joint_ctrl_free(jc);

  /* attitude hold: a rotation about z opposes itself, limits apply */
  fmb_attitude_hold g = {100, 50, 1e9, {0, 0, 0}};
  memset(s, 0, sizeof(double) * (size_t)ns);
  s[5] = 0.01; /* gamma1 */
  double tq[3];
  fmb_attitude_hold_torque(&g, s, ny, 0, tq);
  CHECK_NEAR(tq[2], -100 * sin(0.01), 1e-9);
  CHECK_NEAR(tq[0], 0, 1e-12);
  s[5] = 0, s[ny + 3] = 0.2; /* dalpha1 */
  fmb_attitude_hold_torque(&g, s, ny, 0, tq);
  CHECK_NEAR(tq[0], -10, 1e-12);
  g.torque_max = 3;
  fmb_attitude_hold_torque(&g, s, ny, 0, tq);
  CHECK_NEAR(tq[0], -3, 0);

  /* loop: a moving joint locked conserves the momentum; held wing hinges stay at 0 */
  fmb_loop_options lo;
  fmb_loop_options_default(&lo);
  fmb_loop *L = fmb_loop_create(m, &lo, &err);
  CHECK(L != NULL);
  double *st = fmb_data_state(fmb_loop_data(L));
  memset(st, 0, sizeof(double) * (size_t)ns);
  for (int k = 0; k < 7; k++)
    st[ny + iy[k]] = 0.05 * (k + 1);
  st[ny + 3] = 0.01;
  int q2 = fmb_model_find_coord(m, "q2"), q11 = fmb_model_find_coord(m, "q11");
  CHECK(fmb_loop_prescribe(L, q2, 1) == FMB_OK);
  CHECK(fmb_loop_prescribe(L, q11, 1) == FMB_OK);
  for (int k = 0; k < 50; k++)
    CHECK(fmb_loop_step(L, &err) == FMB_OK);
  CHECK(st[q2] == 0 && st[ny + q2] == 0 && st[q11] == 0);
  fmb_outputs o0, o1;
  fmb_outputs_eval(m, fmb_loop_data(L), &o0, &err);
  for (int k = 0; k < 7; k++)
    CHECK(fmb_loop_lock(L, iy[k], &err) == FMB_OK);
  fmb_outputs_eval(m, fmb_loop_data(L), &o1, &err);
  double dp = 0, dl = 0;
  for (int r = 0; r < 3; r++) {
    dp = fmax(dp, fabs(o1.momentum[r] - o0.momentum[r]));
    dl = fmax(dl, fabs(o1.angmom[r] - o0.angmom[r]));
  }
  printf("lock impulse: momentum change %.3g (scale %.3g), angular %.3g (scale %.3g)\n", dp,
         o0.momentum_scale, dl, o0.angmom_scale);
  CHECK(dp < 1e-10 * o0.momentum_scale);
  CHECK(dl < 1e-10 * o0.angmom_scale);
  for (int k = 0; k < 7; k++)
    CHECK(st[ny + iy[k]] == 0 && fmb_loop_is_locked(L, iy[k]));
  CHECK(o1.energy_kinetic < o0.energy_kinetic); /* a plastic lock dissipates */
  double th[7];
  for (int k = 0; k < 7; k++)
    th[k] = st[iy[k]];
  for (int k = 0; k < 50; k++)
    CHECK(fmb_loop_step(L, &err) == FMB_OK);
  for (int k = 0; k < 7; k++)
    CHECK(st[iy[k]] == th[k]);
  double *tot = calloc((size_t)ny, sizeof(double));
  CHECK(fmb_loop_hinge_torques(L, tot, NULL, NULL, &err) == FMB_OK);
  free(tot);
  CHECK(fmb_loop_lock(L, ny + 3, &err) == FMB_ERR_INPUT);
  fmb_loop_free(L);
  lo.method = (fmb_method)99;
  CHECK(fmb_loop_create(m, &lo, &err) == NULL);
  free(s), free(ds);
  fmb_data_free(d);
  fmb_model_free(m);
  TEST_MAIN_END();
}
