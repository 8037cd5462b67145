/* Joint and base control of the missions (paper §5.2, Fig. 19: "the joint controller" and
 * "the GNC of the base"): computed torque with PD on the joints, and PD attitude hold of
 * the base. Prescribed motion, locking and held coordinates are realized by the closed loop
 * (mission.c) through the core's prescribed coordinates (fmb_data_set_prescribed).
 *
 * Computed torque. With the joints' accelerations commanded to
 *   a = qdd_d + kd (qd_d - qd) + kp (q_d - q),
 * the torque that realizes them on the whole flexible, free-floating system is the
 * constraint force of the reduced solve Z_uu ÿ_u = z̄_u - Z_up a (src/forward.c): the exact
 * inverse dynamics of the joints with the base and the wings moving freely. It is evaluated
 * on a scratch fmb_data at the control instant and held (zero-order hold) by the loop. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/mission.h"
#include "util/errors.h"

struct fmb_joint_ctrl {
  const fmb_model *m;
  fmb_data *d;
  int n, ny, nstate;
  int iy[FMB_MISSION_MAX_JOINTS];
  double effort[FMB_MISSION_MAX_JOINTS]; /* each joint's hinge effort, INFINITY if none */
  double *acc; /* [ny] commanded accelerations of prescribed coordinates */
  double *ds;  /* [nstate] */
  double wrench_base[6];
};

static int ctrl_prescribe(double t, const double *state, double *ydd, void *user) {
  (void)t, (void)state;
  fmb_joint_ctrl *c = user;
  memcpy(ydd, c->acc, sizeof(double) * (size_t)c->ny);
  return 0;
}

static int ctrl_input(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)state, (void)tau;
  fmb_joint_ctrl *c = user;
  for (int k = 0; k < 6; k++)
    wrench[k] += c->wrench_base[k];
  return 0;
}

/* The effort of each joint's hinge (a 1-DOF hinge whose coordinate it is), the default torque
 * limit: INFINITY when the hinge gives none (effort 0). */
static void joint_efforts(const fmb_model *m, int n, const int *joint_iy, double *effort) {
  for (int k = 0; k < n; k++) {
    effort[k] = INFINITY;
    for (int j = 0; j < fmb_model_nbody(m); j++)
      if (fmb_model_hinge_type(m, j) != FMB_HINGE_FREE &&
          fmb_model_hinge_yoff(m, j) == joint_iy[k] && fmb_model_hinge_effort(m, j) > 0)
        effort[k] = fmb_model_hinge_effort(m, j);
  }
}

fmb_joint_ctrl *fmb_joint_ctrl_create(const fmb_model *m, const fmb_options *opt, int n,
                                      const int *joint_iy, fmb_error *err) {
  if (n < 1 || n > FMB_MISSION_MAX_JOINTS) {
    fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "joint controller", "%d joints (1..%d)", n,
               FMB_MISSION_MAX_JOINTS);
    return NULL;
  }
  fmb_joint_ctrl *c = calloc(1, sizeof *c);
  if (!c)
    return NULL;
  c->m = m;
  c->n = n;
  c->ny = fmb_model_ny(m);
  c->nstate = fmb_model_nstate(m);
  memcpy(c->iy, joint_iy, sizeof(int) * (size_t)n);
  joint_efforts(m, n, joint_iy, c->effort);
  c->d = fmb_data_create(m, opt, err);
  c->acc = calloc((size_t)c->ny, sizeof(double));
  c->ds = calloc((size_t)c->nstate, sizeof(double));
  if (!c->d || !c->acc || !c->ds) {
    fmb_joint_ctrl_free(c);
    return NULL;
  }
  for (int k = 0; k < n; k++)
    if (fmb_data_set_prescribed(c->d, joint_iy[k], 1) != FMB_OK) {
      fmb_joint_ctrl_free(c);
      return NULL;
    }
  fmb_data_set_prescribe_fn(c->d, ctrl_prescribe, c);
  fmb_data_set_input(c->d, ctrl_input, c);
  return c;
}

void fmb_joint_ctrl_free(fmb_joint_ctrl *c) {
  if (!c)
    return;
  fmb_data_free(c->d);
  free(c->acc);
  free(c->ds);
  free(c);
}

fmb_status fmb_joint_ctrl_hold(fmb_joint_ctrl *c, int iy) {
  return fmb_data_set_prescribed(c->d, iy, 1);
}

fmb_status fmb_joint_ctrl_torque(fmb_joint_ctrl *c, double t, const double *state,
                                 const double *q_d, const double *qd_d, const double *qdd_d,
                                 const double *kp, const double *kd, const double *tau_max,
                                 const double base_wrench[6], double *tau, fmb_error *err) {
  int ny = c->ny;
  memset(c->acc, 0, sizeof(double) * (size_t)ny);
  for (int k = 0; k < c->n; k++) {
    int i = c->iy[k];
    c->acc[i] = qdd_d[k] + kd[k] * (qd_d[k] - state[ny + i]) + kp[k] * (q_d[k] - state[i]);
  }
  for (int k = 0; k < 6; k++)
    c->wrench_base[k] = base_wrench ? base_wrench[k] : 0.0;
  fmb_status st = fmb_forward(c->m, c->d, t, state, c->ds, err);
  if (st != FMB_OK)
    return st;
  const double *lam = fmb_data_constraint_forces(c->d);
  for (int k = 0; k < c->n; k++) {
    double v = lam[c->iy[k]];
    /* the caller's limit, else (NULL or INFINITY: none set) the hinge's effort */
    double lim = tau_max && isfinite(tau_max[k]) ? tau_max[k] : c->effort[k];
    tau[k] = v > lim ? lim : (v < -lim ? -lim : v);
  }
  return FMB_OK;
}

/* A_01 = Rx(alpha) Ry(beta) Rz(gamma); omega = N(Psi) dPsi (eq. 18, inertial frame). */
void fmb_attitude_hold_torque(const fmb_attitude_hold *g, const double *state, int ny,
                              int base_yoff, double torque[3]) {
  const double *psi = state + base_yoff + 3, *dpsi = state + ny + base_yoff + 3;
  double R[9], Rd[9];
  fmb_euler_xyz_to_matrix(psi, R);
  fmb_euler_xyz_to_matrix(g->euler_ref, Rd);
  /* attitude error as the rotation vector of R Rd^T (small-angle form of its skew part) */
  double E[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double v = 0;
      for (int k = 0; k < 3; k++)
        v += R[3 * i + k] * Rd[3 * j + k];
      E[3 * i + j] = v;
    }
  double e[3] = {0.5 * (E[7] - E[5]), 0.5 * (E[2] - E[6]), 0.5 * (E[3] - E[1])};
  double ca = cos(psi[0]), sa = sin(psi[0]), cb = cos(psi[1]), sb = sin(psi[1]);
  double w[3] = {dpsi[0] + sb * dpsi[2], ca * dpsi[1] - sa * cb * dpsi[2],
                 sa * dpsi[1] + ca * cb * dpsi[2]};
  for (int k = 0; k < 3; k++) {
    double v = -g->kp * e[k] - g->kd * w[k];
    double lim = g->torque_max > 0 ? g->torque_max : INFINITY;
    torque[k] = v > lim ? lim : (v < -lim ? -lim : v);
  }
}
