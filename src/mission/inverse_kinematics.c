/* Inverse kinematics of the manipulator relative to the base frame O1 (paper §6.2: "the
 * joint trajectory is calculated using the inverse kinematic resolution equations"). The
 * forward kinematics are the library's own recursions (eq. 24-36, 57, 63) evaluated on a
 * scratch fmb_data whose base sits at the origin of O1 with zero attitude; the solver is
 * damped least squares with a null-space term that pulls the redundant 7th degree of freedom
 * toward a reference configuration:
 *   dq = z + J^T (J J^T + lambda^2 I)^-1 (e - J z),   z = k (q_ref - q),
 * i.e. the task step plus the projection (I - J+ J) z of the null-space step. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/mission.h"
#include "mission/mission_internal.h"
#include "util/errors.h"

struct fmb_ik {
  const fmb_model *m;
  fmb_data *d;
  int n, ny, body;
  int iy[FMB_MISSION_MAX_JOINTS];
  double offset[3], Roff[9];
  /* workspace */
  double *J;  /* [6][n] */
  double *qw; /* [n] */
  double A6[36], b6[6], work[36 + 24];
  int iwork[12];
};

void fmb_ik_options_default(fmb_ik_options *o) {
  o->damping = 1e-4;
  o->nullspace_gain = 1.0;
  o->tol_pos = 1e-9;
  o->tol_rot = 1e-9;
  o->max_iter = 200;
  o->fd_step = 1e-6;
}

fmb_ik *fmb_ik_create(const fmb_model *m, int n, const int *joint_iy, int body,
                      const double offset[3], const double R_off[9], fmb_error *err) {
  if (n < 1 || n > FMB_MISSION_MAX_JOINTS || body < 0 || body >= fmb_model_nbody(m)) {
    fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "inverse kinematics", "%s",
               "bad joint count or task body");
    return NULL;
  }
  for (int k = 0; k < n; k++)
    if (joint_iy[k] < 0 || joint_iy[k] >= fmb_model_ny(m)) {
      fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "inverse kinematics", "%s",
                 "joint coordinate index out of range");
      return NULL;
    }
  fmb_ik *ik = calloc(1, sizeof *ik);
  if (!ik) {
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "inverse kinematics", "%s", "out of memory");
    return NULL;
  }
  ik->m = m;
  ik->n = n;
  ik->ny = fmb_model_ny(m);
  ik->body = body;
  memcpy(ik->iy, joint_iy, sizeof(int) * (size_t)n);
  memcpy(ik->offset, offset, sizeof ik->offset);
  for (int i = 0; i < 9; i++)
    ik->Roff[i] = R_off ? R_off[i] : (i % 4 == 0);
  ik->d = fmb_data_create(m, NULL, err);
  ik->J = calloc((size_t)(6 * n), sizeof(double));
  ik->qw = calloc((size_t)n, sizeof(double));
  if (!ik->d || !ik->J || !ik->qw) {
    if (ik->d)
      fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "inverse kinematics", "%s", "out of memory");
    fmb_ik_free(ik);
    return NULL;
  }
  return ik;
}

void fmb_ik_free(fmb_ik *ik) {
  if (!ik)
    return;
  fmb_data_free(ik->d);
  free(ik->J);
  free(ik->qw);
  free(ik);
}

fmb_status fmb_ik_forward(fmb_ik *ik, const double *q, double pos[3], double R[9], fmb_error *err) {
  double *s = fmb_data_state(ik->d);
  memset(s, 0, sizeof(double) * (size_t)fmb_model_nstate(ik->m));
  for (int k = 0; k < ik->n; k++)
    s[ik->iy[k]] = q[k];
  fmb_outputs o;
  fmb_status st = fmb_outputs_eval(ik->m, ik->d, &o, err);
  if (st != FMB_OK)
    return st;
  double r[3], A[9];
  fmb_data_body_pose(ik->d, ik->body, r, A);
  for (int i = 0; i < 3; i++) {
    pos[i] = r[i];
    for (int k = 0; k < 3; k++)
      pos[i] += A[3 * i + k] * ik->offset[k];
  }
  if (R)
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double v = 0;
        for (int k = 0; k < 3; k++)
          v += A[3 * i + k] * ik->Roff[3 * k + j];
        R[3 * i + j] = v;
      }
  return FMB_OK;
}

/* Rotation vector (axis * angle) of Ra Rb^T, exact for angles below pi. */
void fmbi_rotation_error(const double Ra[9], const double Rb[9], double e[3]) {
  double E[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double v = 0;
      for (int k = 0; k < 3; k++)
        v += Ra[3 * i + k] * Rb[3 * j + k];
      E[3 * i + j] = v;
    }
  double w[3] = {0.5 * (E[7] - E[5]), 0.5 * (E[2] - E[6]), 0.5 * (E[3] - E[1])};
  double sn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  double cs = 0.5 * (E[0] + E[4] + E[8] - 1.0);
  double ang = atan2(sn, cs);
  double f = sn > 1e-300 ? ang / sn : 1.0;
  for (int i = 0; i < 3; i++)
    e[i] = f * w[i];
}

fmb_status fmb_ik_jacobian(fmb_ik *ik, const double *q, double *J, fmb_error *err) {
  int n = ik->n;
  double h = 1e-6, pp[3], pm[3], Rp[9], Rm[9];
  memcpy(ik->qw, q, sizeof(double) * (size_t)n);
  for (int c = 0; c < n; c++) {
    fmb_status st;
    ik->qw[c] = q[c] + h;
    if ((st = fmb_ik_forward(ik, ik->qw, pp, Rp, err)))
      return st;
    ik->qw[c] = q[c] - h;
    if ((st = fmb_ik_forward(ik, ik->qw, pm, Rm, err)))
      return st;
    ik->qw[c] = q[c];
    double w[3];
    fmbi_rotation_error(Rp, Rm, w); /* R(q+h) R(q-h)^T = exp(2 h [omega_c]) */
    for (int i = 0; i < 3; i++) {
      J[i * n + c] = (pp[i] - pm[i]) / (2 * h);
      J[(3 + i) * n + c] = w[i] / (2 * h);
    }
  }
  return FMB_OK;
}

static double norm3(const double *v) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

fmb_status fmb_ik_solve(fmb_ik *ik, const double pos_d[3], const double R_d[9], const double *q_ref,
                        double *q, const fmb_ik_options *opt, fmb_ik_result *res, fmb_error *err) {
  fmb_ik_options def;
  if (!opt) {
    fmb_ik_options_default(&def);
    opt = &def;
  }
  int n = ik->n;
  double *J = ik->J, p[3], R[9], e[6], z[FMB_MISSION_MAX_JOINTS], dq[FMB_MISSION_MAX_JOINTS];
  fmb_ik_result r = {0, 0, 0, 0};
  double lam2 = opt->damping * opt->damping, k = q_ref ? opt->nullspace_gain : 0.0;
  fmb_status st;
  for (int it = 0;; it++) {
    if ((st = fmb_ik_forward(ik, q, p, R, err)))
      return st;
    for (int i = 0; i < 3; i++)
      e[i] = pos_d[i] - p[i];
    fmbi_rotation_error(R_d, R, e + 3);
    r.pos_residual = norm3(e);
    r.rot_residual = norm3(e + 3);
    r.iterations = it;
    int task_ok = r.pos_residual <= opt->tol_pos && r.rot_residual <= opt->tol_rot;
    if (it >= opt->max_iter) {
      r.converged = task_ok;
      break;
    }
    if ((st = fmb_ik_jacobian(ik, q, J, err)))
      return st;
    /* task step J^T (J J^T + lambda^2 I)^-1 e, and the null-space step projected with the
     * undamped pseudo-inverse, (I - J^T (J J^T)^-1 J) z: a damped projector would leak a
     * part of z into the task and leave a residual of order lambda^2 |J z| */
    for (int c = 0; c < n; c++)
      z[c] = k * (q_ref ? q_ref[c] - q[c] : 0.0);
    double jz[6], x1[6], x2[6], tr = 0;
    for (int i = 0; i < 6; i++) {
      jz[i] = 0;
      for (int c = 0; c < n; c++)
        jz[i] += J[i * n + c] * z[c];
      for (int j = 0; j < 6; j++) {
        double a = 0;
        for (int c = 0; c < n; c++)
          a += J[i * n + c] * J[j * n + c];
        ik->A6[6 * i + j] = a;
      }
      tr += ik->A6[7 * i];
    }
    int iters, fail = 0;
    double A0[36];
    memcpy(A0, ik->A6, sizeof A0);
    for (int i = 0; i < 6; i++) {
      ik->A6[7 * i] += lam2;
      A0[7 * i] += 1e-14 * tr;
    }
    memcpy(ik->b6, e, sizeof e);
    fail |= fmb_solve_gauss(6, ik->A6, ik->b6, x1, 1e-14, 20, ik->work, ik->iwork, &iters) != 0;
    if (k > 0)
      fail |= fmb_solve_gauss(6, A0, jz, x2, 1e-14, 20, ik->work, ik->iwork, &iters) != 0;
    else
      memset(x2, 0, sizeof x2);
    if (fail) {
      r.converged = 0;
      if (res)
        *res = r;
      return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "inverse kinematics", "%s",
                        "J J^T is singular (the arm is at a singularity)");
    }
    double step = 0;
    for (int c = 0; c < n; c++) {
      double v = z[c];
      for (int i = 0; i < 6; i++)
        v += J[i * n + c] * (x1[i] - x2[i]);
      dq[c] = v;
      step = fmax(step, fabs(v));
    }
    /* done when the task is met and the null-space step has died out */
    if (task_ok && step < 1e-11) {
      r.converged = 1;
      break;
    }
    for (int c = 0; c < n; c++)
      q[c] += dq[c];
  }
  if (res)
    *res = r;
  if (!r.converged) {
    char msg[256];
    snprintf(msg, sizeof msg,
             "did not converge in %d iterations: position residual %.3g m, orientation "
             "residual %.3g rad (target out of reach or at a singularity?)",
             r.iterations, r.pos_residual, r.rot_residual);
    return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "inverse kinematics", "%s", msg);
  }
  return FMB_OK;
}
