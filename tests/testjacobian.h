/* Shared checks of the Jacobians (src/engine/jacobian.c) against differences, on any model:
 * the columns of fmb_jacobian_point against central differences of the point's position and
 * of the body's rotation (the axis-angle of R(+h) R(-h)^T) along each rate, a quaternion
 * hinge's omega turning its quaternion by exp(h e_k / 2) on the left (q̇ = 1/2 (0, omega) ⊗ q,
 * omega inertial); and J ẏ against the point's velocity of fmb_data_point_eval. */
#ifndef FLEXMB_TESTJACOBIAN_H
#define FLEXMB_TESTJACOBIAN_H
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/flexmb.h"
#include "testmodels.h"
#include "testutil.h"

/* a random state in the paper's form (angles away from beta = pi/2), made the model's */
static inline void tj_random_state(const fmb_model *m, double *state, double qs, double vs) {
  int ny = fmb_model_ny(m);
  double *ye = calloc(2 * (size_t)ny, sizeof(double));
  for (int i = 0; i < ny; i++) {
    ye[i] = qs * tm_rand();
    ye[ny + i] = vs * tm_rand();
  }
  fmb_state_from_euler_form(m, ye, ye + ny, state);
  free(ye);
}

/* state moved by h along rate iy (positions only) */
static inline void tj_perturb(const fmb_model *m, double *state, int iy, double h) {
  int q = fmb_model_coord_qidx(m, iy);
  if (q >= 0) {
    state[q] += h;
    return;
  }
  int j = 0; /* a quaternion hinge's omega component k: q <- exp(h e_k / 2) ⊗ q */
  while (!(iy >= fmb_model_hinge_yoff(m, j) && iy < fmb_model_hinge_yoff(m, j) + 6))
    j++;
  int k = iy - fmb_model_hinge_yoff(m, j) - 3;
  double *qv = state + fmb_model_hinge_qoff(m, j) + 3, p[4] = {cos(h / 2), 0, 0, 0}, r[4];
  p[1 + k] = sin(h / 2);
  r[0] = p[0] * qv[0] - p[1] * qv[1] - p[2] * qv[2] - p[3] * qv[3];
  r[1] = p[0] * qv[1] + p[1] * qv[0] + p[2] * qv[3] - p[3] * qv[2];
  r[2] = p[0] * qv[2] - p[1] * qv[3] + p[2] * qv[0] + p[3] * qv[1];
  r[3] = p[0] * qv[3] + p[1] * qv[2] - p[2] * qv[1] + p[3] * qv[0];
  memcpy(qv, r, sizeof r);
}

/* the rotation vector of R (axis times angle, |angle| < pi) */
static inline void tj_axis_angle(const double R[9], double w[3]) {
  double v[3] = {0.5 * (R[7] - R[5]), 0.5 * (R[2] - R[6]), 0.5 * (R[3] - R[1])};
  double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), c = 0.5 * (R[0] + R[4] + R[8] - 1);
  double f = s > 1e-300 ? atan2(s, c) / s : 1.0;
  for (int k = 0; k < 3; k++)
    w[k] = f * v[k];
}

typedef struct tj_result {
  double pos, rot; /* worst |J - J_fd| over max |J| */
  double vel;      /* worst |J ẏ - v| over max |J| |ẏ|_1 */
} tj_result;

static inline void tj_worst(tj_result *w, const tj_result *r) {
  w->pos = fmax(w->pos, r->pos), w->rot = fmax(w->rot, r->rot), w->vel = fmax(w->vel, r->vel);
}

/* fmb_jacobian_point of (body, point) at state, on d (and a second data d2 of m for the
 * differences), against differences of step h and the velocity. */
static inline tj_result tj_check_point(const fmb_model *m, fmb_data *d, fmb_data *d2,
                                       const double *state, int body, const double point[3],
                                       double h) {
  tj_result res = {0, 0, 0};
  int ny = fmb_model_ny(m), nq = fmb_model_nq(m), ns = fmb_model_nstate(m);
  double *jp = calloc(3 * (size_t)ny, sizeof(double)), *jr = calloc(3 * (size_t)ny, sizeof(double));
  double *s = calloc((size_t)ns, sizeof(double));
  fmb_error err;
  memcpy(fmb_data_state(d), state, sizeof(double) * (size_t)ns);
  CHECK(fmb_jacobian_point(m, d, body, point, jp, jr, &err) == FMB_OK);
  double v[3], w[3], jmax = 1e-300, pmax = 1e-300, rmax = 1e-300;
  CHECK(fmb_data_point_eval(m, d, body, point, NULL, NULL, v, w, &err) == FMB_OK);
  for (int i = 0; i < 3 * ny; i++)
    pmax = fmax(pmax, fabs(jp[i])), rmax = fmax(rmax, fabs(jr[i]));
  jmax = fmax(pmax, rmax);
  for (int iy = 0; iy < ny; iy++) {
    double pp[3], pm[3], Rp[9], Rm[9], dR[9], rv[3];
    memcpy(s, state, sizeof(double) * (size_t)ns);
    tj_perturb(m, s, iy, h);
    memcpy(fmb_data_state(d2), s, sizeof(double) * (size_t)ns);
    CHECK(fmb_data_point_eval(m, d2, body, point, pp, Rp, NULL, NULL, &err) == FMB_OK);
    memcpy(s, state, sizeof(double) * (size_t)ns);
    tj_perturb(m, s, iy, -h);
    memcpy(fmb_data_state(d2), s, sizeof(double) * (size_t)ns);
    CHECK(fmb_data_point_eval(m, d2, body, point, pm, Rm, NULL, NULL, &err) == FMB_OK);
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) {
        dR[3 * r + c] = 0;
        for (int k = 0; k < 3; k++)
          dR[3 * r + c] += Rp[3 * r + k] * Rm[3 * c + k]; /* R+ R-^T */
      }
    tj_axis_angle(dR, rv);
    for (int r = 0; r < 3; r++) {
      res.pos = fmax(res.pos, fabs(jp[r * ny + iy] - (pp[r] - pm[r]) / (2 * h)) / pmax);
      res.rot = fmax(res.rot, fabs(jr[r * ny + iy] - rv[r] / (2 * h)) / rmax);
    }
  }
  const double *yd = state + nq;
  double yd1 = 1e-300;
  for (int i = 0; i < ny; i++)
    yd1 += fabs(yd[i]);
  for (int r = 0; r < 3; r++) {
    double jv = 0, jw = 0;
    for (int i = 0; i < ny; i++)
      jv += jp[r * ny + i] * yd[i], jw += jr[r * ny + i] * yd[i];
    res.vel = fmax(res.vel, fmax(fabs(jv - v[r]), fabs(jw - w[r])) / (jmax * yd1));
  }
  free(jp), free(jr), free(s);
  return res;
}
#endif
