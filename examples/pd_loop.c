/* A control loop of your own around flexmb (docs/c_api.md): a joint-space PD controller on the
 * post-impact flexible model, sampled at its own rate and held between samples (zero-order
 * hold) in the data's control buffer, stepped by Gill at dt with the run's guards on.
 *
 *   pd_loop [MODEL] [--rate HZ] [--dt S] [--seconds T] [--kp KP] [--kd KD]
 *
 * --rate 1000 --dt 0.001 is a 1 kHz loop (the controller at every step); --rate 50 the same
 * controller sampled every 20 ms, its torques held in between. The gains (default 1000 N m/rad,
 * 1000 N m s/rad on every joint) are stable at both rates; --kd 1500 is not at 50 Hz: the
 * torques grow without bound, and the health monitor stops the loop. The end:
 * the joints' error, the largest torque, columns read by name and what the monitor saw. A step
 * the integrator cannot take (--dt 0.05 on this 13.5 Hz coupled system) is stopped before it
 * moves. */
#include <flexmb/files.h>
#include <flexmb/flexmb.h>
#include <flexmb/run.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NJ 7

static const char *const joint[NJ] = {"theta1", "theta2", "theta3", "theta4",
                                      "theta5", "theta6", "theta7"};
/* the capture configuration (eq. 124) and the target, 0.1 rad away on every joint */
static const double q0_deg[NJ] = {60, 90, 0, -60, 0, -30, 110};

static int fail(const char *what, const fmb_error *err) {
  char msg[2048];
  fprintf(stderr, "%s: %s\n", what, fmb_error_format(err, msg, sizeof msg));
  return err->status ? (int)err->status : 1;
}

int main(int argc, char **argv) {
  const char *path = "models/post_impact_flex.yaml";
  double rate = 1000, dt = 0.001, seconds = 5, kp = 1000, kd = 1000;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--rate") && a + 1 < argc)
      rate = atof(argv[++a]);
    else if (!strcmp(argv[a], "--dt") && a + 1 < argc)
      dt = atof(argv[++a]);
    else if (!strcmp(argv[a], "--seconds") && a + 1 < argc)
      seconds = atof(argv[++a]);
    else if (!strcmp(argv[a], "--kp") && a + 1 < argc)
      kp = atof(argv[++a]);
    else if (!strcmp(argv[a], "--kd") && a + 1 < argc)
      kd = atof(argv[++a]);
    else
      path = argv[a];
  }
  long every = lround(1.0 / (rate * dt)); /* steps per control sample */
  if (!(dt > 0) || !(rate > 0) || every < 1 || !(seconds > 0)) {
    fprintf(stderr, "--dt, --rate and --seconds must be > 0, the rate at most 1/dt\n");
    return 2;
  }
  fmb_error err;
  fmb_model *m = fmb_model_load(path, &err);
  if (!m)
    return fail(path, &err);
  /* positions by position index (fmb_model_coord_qidx), rates and forces by rate index */
  int iy[NJ], iq[NJ], nq = fmb_model_nq(m);
  for (int k = 0; k < NJ; k++) {
    iy[k] = fmb_model_find_coord(m, joint[k]);
    iq[k] = iy[k] >= 0 ? fmb_model_coord_qidx(m, iy[k]) : -1;
    if (iq[k] < 0) {
      fprintf(stderr, "%s: no joint coordinate %s\n", path, joint[k]);
      fmb_model_free(m);
      return 2;
    }
  }
  fmb_data *d = fmb_data_create(m, NULL, &err);
  fmb_stepper *gill =
      d ? fmb_stepper_create_with(FMB_METHOD_GILL, fmb_model_nstate(m), NULL, &err) : NULL;
  if (!gill) {
    fmb_data_free(d);
    fmb_model_free(m);
    return fail("set-up", &err);
  }
  double *s = fmb_data_state(d), *ctrl = fmb_data_ctrl(d), ref[NJ];
  for (int k = 0; k < NJ; k++) {
    s[iq[k]] = q0_deg[k] * (3.14159265358979323846 / 180);
    ref[k] = s[iq[k]] + 0.1;
  }
  fmb_data_set_health(d, NULL); /* the CLI's step guard and health monitor in every step */
  long nsteps = lround(seconds / dt), k = 0;
  double tau_max = 0;
  fmb_status st = FMB_OK;
  for (; k < nsteps && st == FMB_OK; k++) {
    if (k % every == 0) /* the controller's sample: read the state, write the held torques */
      for (int j = 0; j < NJ; j++) {
        ctrl[iy[j]] = kp * (ref[j] - s[iq[j]]) - kd * s[nq + iy[j]];
        tau_max = fmax(tau_max, fabs(ctrl[iy[j]]));
      }
    st = fmb_step(m, d, gill, dt, &err);
  }
  int rc = 0;
  if (st != FMB_OK) {
    char msg[2048];
    printf("stopped after %ld steps: %s\n", k - 1, fmb_error_format(&err, msg, sizeof msg));
    printf("largest torque until then %.3g N m\n", tau_max);
    rc = (int)st;
  } else {
    double emax = 0, tip, ee, e;
    for (int j = 0; j < NJ; j++)
      emax = fmax(emax, fabs(ref[j] - s[iq[j]]));
    fmb_health_report h;
    if (fmb_column_value(m, d, "tip11_y", &tip, &err) != FMB_OK ||
        fmb_column_value(m, d, "ee_x", &ee, &err) != FMB_OK ||
        fmb_column_value(m, d, "energy_total", &e, &err) != FMB_OK ||
        fmb_data_health(d, &h) != FMB_OK) {
      rc = fail("columns", &err);
    } else {
      printf("PD at %g Hz (dt = %g s, hold %ld steps): t = %g s, largest joint error %.4f rad, "
             "largest torque %.1f N m\n",
             rate, dt, every, fmb_data_time(d), emax, tau_max);
      printf("tip11_y = %.6f m, ee_x = %.6f m, energy_total = %.6f J\n", tip, ee, e);
      printf("health: energy drift %.3g, momentum drift %.3g (%s), %ld samples, %d warnings\n",
             h.energy_drift, fmax(h.momentum_drift, h.angmom_drift),
             h.momentum_checked ? "checked" : "not checked", h.samples, h.warnings);
    }
  }
  fmb_stepper_free(gill);
  fmb_data_free(d);
  fmb_model_free(m);
  return rc;
}
