/* Missions (src/mission/mission.c, src/mission/mission_file.c): the closed-loop API, the shipped
 * mission scenarios and the trends of the paper's §6, asserted on measured values:
 *  - fast berthing vibrates more than slow, for B2 and B11; B11 more than B2;
 *  - the quintic circle leaves less residual vibration than the cubic one, both wings;
 *  - prescribed motion and a stiff computed-torque controller give nearly the same response;
 *  - momentum is conserved with a free-floating base;
 *  - OUT.summary.json has the keys, bad mission sections are reported with file and line.
 * The runs use dt = 0.02 s (mode 3 of B2 at 6.5 Hz: omega dt = 0.8) to keep the suite short;
 * the figures at the scenarios' dt = 0.01 s are in docs/missions.md. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/mission.h"
#include "testmodels.h"
#include "testutil.h"

static int tip(const fmb_mission_summary *s, const char *name) {
  for (int i = 0; i < s->n_tips; i++)
    if (!strcmp(s->tip_column[i], name))
      return i;
  return -1;
}

static int run(const char *rel, double dt, double ik_dt, fmb_mission *ms, fmb_mission_summary *sum,
               void (*edit)(fmb_mission *), double t_final) {
  fmb_scenario *sc = tm_scenario(rel);
  if (!sc)
    return 0;
  fmb_error err;
  int ok = fmb_mission_load(sc, ms, &err) == FMB_OK;
  if (ok) {
    if (ik_dt > 0)
      ms->ik_sample_dt = ik_dt;
    if (edit)
      edit(ms);
    fmb_run_options ro;
    fmb_run_options_default(&ro);
    ro.dt_set = 1, ro.dt = dt;
    if (t_final > 0)
      ro.t_final_set = 1, ro.t_final = t_final;
    ok = fmb_mission_run(sc, ms, &ro, NULL, sum, &err) == FMB_OK;
  }
  if (!ok) {
    char b[2048];
    fprintf(stderr, "%s: %s\n", rel, fmb_error_format(&err, b, sizeof b));
  }
  fmb_scenario_free(sc);
  return ok;
}

/* --- the closed-loop API with a user controller --- */
typedef struct {
  const fmb_model *m;
  int calls;
  double last_t;
  int iy1;
} user_ctl;
static int my_controller(double t, const double *state, double *tau, double wrench[6], void *u) {
  user_ctl *c = u;
  int ny = fmb_model_ny(c->m);
  c->calls++;
  c->last_t = t;
  /* PD on theta1 toward 0.3 rad, a constant base force along x */
  tau[c->iy1] = 50.0 * (0.3 - state[c->iy1]) - 20.0 * state[ny + c->iy1];
  wrench[0] = 2.0;
  return 0;
}

static void to_ct(fmb_mission *ms) {
  ms->control = FMB_CONTROL_COMPUTED_TORQUE;
  ms->control_dt = 0.01;
  for (int k = 0; k < ms->n_joints; k++)
    ms->kp[k] = 400, ms->kd[k] = 40, ms->tau_max[k] = 500;
}

int main(void) {
  static fmb_mission ms;
  fmb_mission_summary fast, slow, cub, qui, pr, ct;

  /* --- berthing: fast (30 s) vs slow (90 s) --- */
  CHECK(run("models/scenarios/berthing_fast.yaml", 0.02, 0, &ms, &fast, NULL, 0));
  CHECK(run("models/scenarios/berthing_slow.yaml", 0.02, 0, &ms, &slow, NULL, 0));
  int b2 = tip(&fast, "tip2_y"), b11 = tip(&fast, "tip11_y");
  CHECK(b2 >= 0 && b11 >= 0 && fast.n_tips == 4);
  if (b2 < 0 || b11 < 0)
    TEST_MAIN_END();
  printf("berthing max |tip| during motion (mm): fast B2 %.3f B11 %.3f; slow B2 %.3f B11 %.3f\n",
         1e3 * fast.tip_max_motion[b2], 1e3 * fast.tip_max_motion[b11],
         1e3 * slow.tip_max_motion[b2], 1e3 * slow.tip_max_motion[b11]);
  printf("berthing residual (mm): fast B2 %.3f B11 %.3f; slow B2 %.3f B11 %.3f\n",
         1e3 * fast.tip_max_residual[b2], 1e3 * fast.tip_max_residual[b11],
         1e3 * slow.tip_max_residual[b2], 1e3 * slow.tip_max_residual[b11]);
  CHECK(fast.tip_max_motion[b2] > 2 * slow.tip_max_motion[b2]);
  CHECK(fast.tip_max_motion[b11] > 2 * slow.tip_max_motion[b11]);
  CHECK(fast.tip_max_residual[b2] > slow.tip_max_residual[b2]);
  CHECK(fast.tip_max_residual[b11] > slow.tip_max_residual[b11]);
  CHECK(fast.tip_max_motion[b11] > 5 * fast.tip_max_motion[b2]);
  CHECK(slow.tip_max_motion[b11] > 5 * slow.tip_max_motion[b2]);
  /* the same joint path: the base ends at the same pose, whatever the speed */
  for (int i = 0; i < 3; i++) {
    CHECK_NEAR(fast.base_pos1[i], slow.base_pos1[i], 5e-3);
    CHECK_NEAR(fast.base_euler1[i], slow.base_euler1[i], 5e-3);
  }
  CHECK(fast.run.momentum_drift < 1e-10 && fast.run.angmom_drift < 1e-10);
  CHECK(slow.run.momentum_drift < 1e-10 && slow.run.angmom_drift < 1e-10);
  CHECK(fast.track_max_pos_error < 1e-12 && slow.track_max_pos_error < 1e-12);

  /* --- circle: cubic vs quintic phi(t) --- */
  CHECK(run("models/scenarios/circle_cubic.yaml", 0.02, 0.25, &ms, &cub, NULL, 0));
  CHECK(run("models/scenarios/circle_quintic.yaml", 0.02, 0.25, &ms, &qui, NULL, 0));
  printf("circle residual (mm): cubic B2 %.4f B11 %.4f; quintic B2 %.4f B11 %.4f\n",
         1e3 * cub.tip_max_residual[b2], 1e3 * cub.tip_max_residual[b11],
         1e3 * qui.tip_max_residual[b2], 1e3 * qui.tip_max_residual[b11]);
  printf("circle during motion (mm): cubic B2 %.4f B11 %.4f; quintic B2 %.4f B11 %.4f\n",
         1e3 * cub.tip_max_motion[b2], 1e3 * cub.tip_max_motion[b11], 1e3 * qui.tip_max_motion[b2],
         1e3 * qui.tip_max_motion[b11]);
  for (int i = 0; i < cub.n_tips; i++)
    CHECK(qui.tip_max_residual[i] < cub.tip_max_residual[i]);
  CHECK(qui.tip_max_residual[b2] < 0.5 * cub.tip_max_residual[b2]);
  CHECK(cub.ik_samples == 376 &&
        /* 0.25 s moved to 0.2 s: 375 divides 3750 steps */ cub.ik_max_pos_residual < 1e-9 &&
        cub.ik_max_rot_residual < 1e-9);
  /* the target follows the circle relative to O1 (spline between IK samples) */
  printf("circle tracking in O1: %.3g m, %.3g rad\n", cub.track_max_pos_error,
         cub.track_max_rot_error);
  CHECK(cub.track_max_pos_error < 1e-5 && cub.track_max_rot_error < 1e-5);
  printf("circle momentum drift: cubic %.3g / %.3g, quintic %.3g / %.3g\n", cub.run.momentum_drift,
         cub.run.angmom_drift, qui.run.momentum_drift, qui.run.angmom_drift);
  CHECK(cub.run.momentum_drift < 1e-9 && cub.run.angmom_drift < 1e-9);
  CHECK(qui.run.momentum_drift < 1e-9 && qui.run.angmom_drift < 1e-9);

  /* --- prescribed motion vs a stiff computed-torque controller (fast berthing to 34 s) --- */
  CHECK(run("models/scenarios/berthing_fast.yaml", 0.01, 0, &ms, &pr, NULL, 34));
  CHECK(run("models/scenarios/berthing_fast.yaml", 0.01, 0, &ms, &ct, to_ct, 34));
  printf("prescribed vs computed torque: B11 %.4f / %.4f mm, B2 %.4f / %.4f mm, tracking %.3g "
         "m, base end diff %.3g m\n",
         1e3 * pr.tip_max_motion[b11], 1e3 * ct.tip_max_motion[b11], 1e3 * pr.tip_max_motion[b2],
         1e3 * ct.tip_max_motion[b2], ct.track_max_pos_error,
         fabs(pr.base_pos1[0] - ct.base_pos1[0]) + fabs(pr.base_pos1[1] - ct.base_pos1[1]));
  CHECK(fabs(pr.tip_max_motion[b11] - ct.tip_max_motion[b11]) < 0.02 * pr.tip_max_motion[b11]);
  CHECK(fabs(pr.tip_max_residual[b11] - ct.tip_max_residual[b11]) <
        0.05 * pr.tip_max_residual[b11]);
  CHECK(fabs(pr.tip_max_motion[b2] - ct.tip_max_motion[b2]) < 0.5 * pr.tip_max_motion[b2]);
  CHECK(ct.track_max_pos_error < 1e-4);
  for (int i = 0; i < 3; i++) {
    CHECK_NEAR(pr.base_pos1[i], ct.base_pos1[i], 1e-4);
    CHECK_NEAR(pr.base_euler1[i], ct.base_euler1[i], 1e-4);
  }
  for (int k = 0; k < ct.n_joints; k++)
    CHECK_NEAR(pr.peak_torque_motion[k], ct.peak_torque_motion[k],
               0.1 * pr.peak_torque_motion[k] + 0.5);
  printf("computed torque: momentum drift %.3g, angular %.3g\n", ct.run.momentum_drift,
         ct.run.angmom_drift);
  CHECK(ct.run.momentum_drift < 1e-8 && ct.run.angmom_drift < 1e-8);

  /* --- the closed-loop API: controller at the control rate, zero-order hold --- */
  fmb_model *m = tm_load("models/post_impact_flex.yaml");
  CHECK(m != NULL);
  if (m) {
    fmb_loop_options lo;
    fmb_loop_options_default(&lo);
    lo.dt = 0.01;
    lo.control_dt = 0.05;
    fmb_error err;
    fmb_loop *L = fmb_loop_create(m, &lo, &err);
    user_ctl uc = {m, 0, -1, fmb_model_find_coord(m, "theta1")};
    fmb_loop_set_controller(L, my_controller, &uc);
    int hold[4] = {fmb_model_find_coord(m, "q2"), fmb_model_find_coord(m, "q3"),
                   fmb_model_find_coord(m, "q11"), fmb_model_find_coord(m, "q12")};
    for (int k = 0; k < 4; k++)
      fmb_loop_prescribe(L, hold[k], 1);
    fmb_outputs o0, o1;
    fmb_outputs_eval(m, fmb_loop_data(L), &o0, &err);
    int zoh_ok = 1;
    double held = 0;
    for (int k = 0; k < 200; k++) {
      CHECK(fmb_loop_step(L, &err) == FMB_OK);
      double tnow = fmb_loop_tau(L)[uc.iy1];
      if (k % 5 != 0 && tnow != held)
        zoh_ok = 0;
      held = tnow;
    }
    fmb_outputs_eval(m, fmb_loop_data(L), &o1, &err);
    CHECK(uc.calls == 40);
    CHECK_NEAR(uc.last_t, 1.95, 1e-9);
    CHECK(zoh_ok);
    /* the base force changes the linear momentum by F t; the joint torque is internal (to
     * the integration error of Gill at dt = 0.01 s, which does not conserve momentum
     * exactly: measured 7e-8 and 1e-6 kg m/s) */
    printf("loop: momentum change %.10g (F t = 4), %.3g\n", o1.momentum[0] - o0.momentum[0],
           o1.momentum[1] - o0.momentum[1]);
    CHECK_NEAR(o1.momentum[0] - o0.momentum[0], 2.0 * 2.0, 1e-5);
    CHECK_NEAR(o1.momentum[1] - o0.momentum[1], 0, 1e-5);
    CHECK(fmb_data_state(fmb_loop_data(L))[uc.iy1] > 0.05);
    fmb_loop_free(L);
    fmb_model_free(m);
  }

  /* --- flexmb run on a mission: OUT.csv and OUT.summary.json --- */
  char cmd[4096];
  snprintf(cmd, sizeof cmd,
           "%s run %s/models/scenarios/berthing_fast.yaml -o mission_cli.csv --t-final 1 "
           "--dt 0.02 -q",
           FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  remove("mission_cli.summary.json");
  CHECK(system(cmd) == 0);
  FILE *fp = fopen("mission_cli.summary.json", "r");
  CHECK(fp != NULL);
  if (fp) {
    static char buf[16384];
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = 0;
    fclose(fp);
    CHECK(strstr(buf, "\"max_tip_deflection_m\": {\"tip2_y\": ") != NULL);
    CHECK(strstr(buf, "\"residual_tip_deflection_m\": {\"tip2_y\": ") != NULL);
    CHECK(strstr(buf, "\"tip11_y\"") && strstr(buf, "\"tip12_y\"") && strstr(buf, "\"tip3_y\""));
    CHECK(strstr(buf, "\"peak_joint_torque_Nm\"") && strstr(buf, "\"base_position_change_m\""));
  }
  fp = fopen("mission_cli.csv", "r");
  CHECK(fp != NULL);
  if (fp) {
    static char line[65536];
    CHECK(fgets(line, sizeof line, fp) != NULL);
    CHECK(strstr(line, "tip11_y") && strstr(line, "target_x") && strstr(line, "tau_theta1"));
    int rows = 0;
    while (fgets(line, sizeof line, fp))
      rows++;
    CHECK(rows == 26); /* t = 0 .. 1 s, a row every 2 steps of 0.02 s */
    fclose(fp);
  }

  /* --- bad mission sections: file, line, field --- */
  static const struct {
    const char *file;
    int line;
    const char *text;
  } bad[] = {{"mission_bad_type.yaml", 8, "type must be one of joint, circle"},
             {"mission_bad_hold.yaml", 8, "no coordinate 'q99'"},
             {"mission_bad_final.yaml", 10, "final_deg"},
             {"mission_bad_gain.yaml", 10, "torque_limit"},
             {"mission_bad_key.yaml", 8, "speed"},
             {"mission_bad_task.yaml", 11, "B77"}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", FLEXMB_TEST_DATA, bad[k].file);
    fmb_error err;
    fmb_scenario *sc = fmb_scenario_load(path, &err);
    CHECK(sc != NULL);
    if (!sc)
      continue;
    fmb_status st = fmb_mission_load(sc, &ms, &err);
    char b[2048];
    fmb_error_format(&err, b, sizeof b);
    printf("  %s\n", b);
    CHECK(st == FMB_ERR_INPUT);
    CHECK(err.line == bad[k].line);
    CHECK(strstr(err.file, bad[k].file) != NULL);
    CHECK(strstr(err.msg, bad[k].text) != NULL);
    fmb_scenario_free(sc);
  }
  TEST_MAIN_END();
}
