/* Trajectory planning of the missions (paper §6): point-to-point polynomials of the joints
 * (eq. 126-128 cubic, the quintic of eq. 136-138), the Cartesian circle of eq. 129-133, and
 * C2 splines through sampled joint trajectories (the inverse kinematics of a Cartesian path). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/mission.h"

void fmb_poly_init(fmb_poly *p, fmb_profile profile, double x0, double xf, double tf) {
  memset(p, 0, sizeof *p);
  p->tf = tf;
  p->x0 = x0;
  p->xf = xf;
  double dx = xf - x0;
  p->c[0] = x0; /* a_0 = x0, a_1 = 0 (zero initial rate) */
  if (!(tf > 0))
    return;
  if (profile == FMB_PROFILE_QUINTIC) {
    /* eq. 138, with a_2 = 0 (zero initial acceleration); conventions §6: the printed a_5
     * has the wrong sign, a_5 = +6 (phi_f - phi_0) / tf^5 is what meets eq. 136 */
    p->c[3] = 10.0 * dx / (tf * tf * tf);
    p->c[4] = -15.0 * dx / (tf * tf * tf * tf);
    p->c[5] = 6.0 * dx / (tf * tf * tf * tf * tf);
  } else {
    /* eq. 128 */
    p->c[2] = 3.0 * dx / (tf * tf);
    p->c[3] = -2.0 * dx / (tf * tf * tf);
  }
}

void fmb_poly_eval(const fmb_poly *p, double t, double *x, double *xd, double *xdd) {
  double v, r = 0, a = 0;
  /* [0, tf] closed: at t = 0 and t = tf the polynomial's own (one-sided) acceleration, which
   * the integrator's stages at the ends of the motion need (a cubic starts and stops with a
   * jump of acceleration) */
  double eps = 1e-9 * p->tf; /* rounding of stage times (k dt + h) must not leave the ends */
  if (t < -eps || !(p->tf > 0)) {
    v = t < 0 ? p->x0 : p->xf;
  } else if (t > p->tf + eps) {
    v = p->xf;
  } else {
    t = t < 0 ? 0 : (t > p->tf ? p->tf : t);
    /* Horner on eq. 126 / 137 and its derivatives */
    const double *c = p->c;
    v = ((((c[5] * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
    r = (((5 * c[5] * t + 4 * c[4]) * t + 3 * c[3]) * t + 2 * c[2]) * t + c[1];
    a = ((20 * c[5] * t + 12 * c[4]) * t + 6 * c[3]) * t + 2 * c[2];
  }
  if (x)
    *x = v;
  if (xd)
    *xd = r;
  if (xdd)
    *xdd = a;
}

void fmb_circle_eval(const fmb_circle *c, double t, double p[3], double v[3], double a[3]) {
  double phi, dphi, ddphi;
  fmb_poly_eval(&c->phi, t, &phi, &dphi, &ddphi);
  double s = sin(phi), co = cos(phi), r = c->radius;
  /* eq. 133 and its time derivatives */
  if (p) {
    p[0] = c->center[0];
    p[1] = c->center[1] - r * s;
    p[2] = c->center[2] + r * co;
  }
  if (v) {
    v[0] = 0;
    v[1] = -r * co * dphi;
    v[2] = -r * s * dphi;
  }
  if (a) {
    a[0] = 0;
    a[1] = r * s * dphi * dphi - r * co * ddphi;
    a[2] = -r * co * dphi * dphi - r * s * ddphi;
  }
}

/* ---------------------------------------------------------------------------------------
 * Clamped cubic splines on a uniform grid
 * ------------------------------------------------------------------------------------- */

struct fmb_spline {
  int n, dim;
  double h;
  double *y; /* [n][dim] samples */
  double *M; /* [n][dim] second derivatives at the samples */
};

fmb_spline *fmb_spline_create(int n, int dim, double h, const double *values, const double *s0,
                              const double *s1) {
  return fmb_spline_create_err(n, dim, h, values, s0, s1, NULL);
}

fmb_spline *fmb_spline_create_err(int n, int dim, double h, const double *values, const double *s0,
                                  const double *s1, fmb_error *err) {
  if (n < 2 || dim < 1 || !(h > 0) || !isfinite(h) || !values) {
    fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "fmb_spline_create",
               "a spline needs n_samples >= 2, dim >= 1, a finite step h > 0 and the samples, "
               "got n_samples = %d, dim = %d, h = %g%s",
               n, dim, h, values ? "" : ", values NULL");
    return NULL;
  }
  fmb_spline *s = calloc(1, sizeof *s);
  double *cp = malloc(sizeof(double) * (size_t)n), *rhs = malloc(sizeof(double) * (size_t)n);
  if (s) {
    s->y = malloc(sizeof(double) * (size_t)(n * dim));
    s->M = malloc(sizeof(double) * (size_t)(n * dim));
  }
  if (!s || !s->y || !s->M || !cp || !rhs) {
    free(cp), free(rhs);
    fmb_spline_free(s);
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "fmb_spline_create",
               "out of memory for a spline of %d samples of %d values", n, dim);
    return NULL;
  }
  s->n = n, s->dim = dim, s->h = h;
  memcpy(s->y, values, sizeof(double) * (size_t)(n * dim));
  for (int k = 0; k < dim; k++) {
    const double *y = values;
#define Y(i) y[(i)*dim + k]
    double a0 = s0 ? s0[k] : 0.0, a1 = s1 ? s1[k] : 0.0;
    /* tridiagonal system for M (clamped ends): sub = sup = 1, diag 2 at the ends, 4 inside */
    for (int i = 0; i < n; i++) {
      if (i == 0)
        rhs[i] = 6.0 / h * ((Y(1) - Y(0)) / h - a0);
      else if (i == n - 1)
        rhs[i] = 6.0 / h * (a1 - (Y(n - 1) - Y(n - 2)) / h);
      else
        rhs[i] = 6.0 / (h * h) * (Y(i + 1) - 2.0 * Y(i) + Y(i - 1));
    }
#undef Y
    /* Thomas algorithm */
    double diag0 = 2.0;
    cp[0] = 1.0 / diag0;
    rhs[0] /= diag0;
    for (int i = 1; i < n; i++) {
      double di = (i == n - 1) ? 2.0 : 4.0;
      double den = di - cp[i - 1];
      cp[i] = 1.0 / den;
      rhs[i] = (rhs[i] - rhs[i - 1]) / den;
    }
    s->M[(n - 1) * dim + k] = rhs[n - 1];
    for (int i = n - 2; i >= 0; i--) {
      rhs[i] -= cp[i] * rhs[i + 1];
      s->M[i * dim + k] = rhs[i];
    }
  }
  free(cp), free(rhs);
  return s;
}

void fmb_spline_free(fmb_spline *s) {
  if (!s)
    return;
  free(s->y);
  free(s->M);
  free(s);
}

double fmb_spline_duration(const fmb_spline *s) {
  return s->h * (s->n - 1);
}

void fmb_spline_eval(const fmb_spline *s, double t, double *x, double *xd, double *xdd) {
  int dim = s->dim, n = s->n;
  double h = s->h, T = h * (n - 1);
  double eps = 1e-9 * T;
  if (t < -eps || t > T + eps) { /* held outside; the ends themselves as in fmb_poly_eval */
    int i = t < 0 ? 0 : n - 1;
    for (int k = 0; k < dim; k++) {
      if (x)
        x[k] = s->y[i * dim + k];
      if (xd)
        xd[k] = 0.0;
      if (xdd)
        xdd[k] = 0.0;
    }
    return;
  }
  t = t < 0 ? 0 : (t > T ? T : t);
  int i = (int)floor(t / h);
  if (i > n - 2)
    i = n - 2;
  double u = t - h * i, w = h - u;
  for (int k = 0; k < dim; k++) {
    double y0 = s->y[i * dim + k], y1 = s->y[(i + 1) * dim + k];
    double M0 = s->M[i * dim + k], M1 = s->M[(i + 1) * dim + k];
    double c0 = y0 / h - M0 * h / 6.0, c1 = y1 / h - M1 * h / 6.0;
    if (x)
      x[k] = M0 * w * w * w / (6.0 * h) + M1 * u * u * u / (6.0 * h) + c0 * w + c1 * u;
    if (xd)
      xd[k] = -M0 * w * w / (2.0 * h) + M1 * u * u / (2.0 * h) - c0 + c1;
    if (xdd)
      xdd[k] = (M0 * w + M1 * u) / h;
  }
}
