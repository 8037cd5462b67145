/* Lagrange's equations by finite differences of the kinetic energy alone:
 * d/dt(dT/dẏ) - dT/dy = Q (hinge torques, elastic and damping forces of eq. 92), checked
 * against the ÿ of fmb_forward with the given options. p = dT/dẏ = Z ẏ comes from the
 * term-by-term assembly. Returns the largest residual relative to the largest term. */
#ifndef FLEXMB_TESTLAGRANGE_H
#define FLEXMB_TESTLAGRANGE_H
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/model_internal.h"
#include "testmodels.h"
#include "testutil.h"

typedef struct {
  const double *tau;
  int ny;
} tau_in;

static inline int const_tau(double t, const double *s, double *tau, double *w, void *u) {
  (void)t, (void)s, (void)w;
  tau_in *ti = u;
  memcpy(tau, ti->tau, sizeof(double) * (size_t)ti->ny);
  return 0;
}

static inline double kinetic(const fmb_model *m, fmb_data *d, const double *y, const double *yd) {
  int ny = m->ny;
  double *s = fmb_data_state(d);
  memcpy(s, y, sizeof(double) * (size_t)ny);
  memcpy(s + ny, yd, sizeof(double) * (size_t)ny);
  fmb_outputs o;
  fmb_error err;
  fmb_outputs_eval(m, d, &o, &err);
  return o.energy_kinetic;
}

/* p = dT/dẏ = Z(y) ẏ */
static inline void gen_momentum(const fmb_model *m, fmb_data *d, const double *y, const double *yd,
                                double *p) {
  int ny = m->ny;
  double *s = calloc((size_t)m->nstate, 8), *ds = calloc((size_t)m->nstate, 8);
  memcpy(s, y, sizeof(double) * (size_t)ny);
  memcpy(s + ny, yd, sizeof(double) * (size_t)ny);
  fmb_error err;
  fmb_forward(m, d, 0, s, ds, &err);
  for (int i = 0; i < ny; i++) {
    p[i] = 0;
    for (int k = 0; k < ny; k++)
      p[i] += d->Z[i * ny + k] * yd[k];
  }
  free(s), free(ds);
}

static inline double lagrange_residual(const fmb_model *m, const fmb_options *opt, int trials) {
  int ny = m->ny;
  fmb_data *d = fmb_data_create(m, opt, NULL);
  fmb_options oj;
  fmb_options_default(&oj);
  oj.assembly = FMB_ASSEMBLY_JOURDAIN; /* forms Z for p = Z ydot */
  fmb_data *dz = fmb_data_create(m, &oj, NULL);
  double *s = calloc((size_t)m->nstate, 8), *ds = calloc((size_t)m->nstate, 8);
  double *tau = calloc((size_t)ny, 8), *y = calloc((size_t)ny, 8), *yd = calloc((size_t)ny, 8);
  double *ydd = calloc((size_t)ny, 8), *pp = calloc((size_t)ny, 8), *pm = calloc((size_t)ny, 8);
  double *y2 = calloc((size_t)ny, 8), *v2 = calloc((size_t)ny, 8);
  tau_in ti = {tau, ny};
  double worst = 0;
  for (int tr = 0; tr < trials; tr++) {
    tm_random_state(m, s, 1.0, 0.8);
    for (int j = 0; j < m->n; j++) /* forces on the revolute and prismatic coordinates only */
      if (fmbi_hinge_one_dof(&m->hinge[j]))
        tau[m->hinge[j].yoff] = 5 * tm_rand();
    fmb_data_set_input(d, const_tau, &ti);
    fmb_error err;
    CHECK(fmb_forward(m, d, 0, s, ds, &err) == FMB_OK);
    for (int i = 0; i < ny; i++)
      y[i] = s[i], yd[i] = s[ny + i], ydd[i] = ds[ny + i];
    double h = 1e-5;
    for (int sg = -1; sg <= 1; sg += 2) {
      for (int i = 0; i < ny; i++)
        y2[i] = y[i] + sg * h * yd[i] + 0.5 * h * h * ydd[i], v2[i] = yd[i] + sg * h * ydd[i];
      gen_momentum(m, dz, y2, v2, sg > 0 ? pp : pm);
    }
    double scale = 0;
    double *res = calloc((size_t)ny, 8);
    for (int i = 0; i < ny; i++) {
      double dpdt = (pp[i] - pm[i]) / (2 * h);
      memcpy(y2, y, sizeof(double) * (size_t)ny);
      double e = 1e-6;
      y2[i] = y[i] + e;
      double Tp = kinetic(m, d, y2, yd);
      y2[i] = y[i] - e;
      double Tm = kinetic(m, d, y2, yd);
      double dTdy = (Tp - Tm) / (2 * e);
      double Q = tau[i];
      for (int j = 0; j < m->n; j++) { /* elastic and damping forces of eq. 92 */
        const fmbi_body *b = &m->body[j];
        int a0 = m->hinge[j].yoff + m->hinge[j].nq;
        if (i >= a0 && i < a0 + b->nmodes) {
          int k = i - a0;
          Q -= b->omega[k] * b->omega[k] * y[i] + 2 * b->zeta[k] * b->omega[k] * yd[i];
        }
      }
      res[i] = dpdt - dTdy - Q;
      scale = fmax(scale, fmax(fabs(dpdt), fmax(fabs(dTdy), fabs(Q))));
    }
    for (int i = 0; i < ny; i++)
      worst = fmax(worst, fabs(res[i]) / scale);
    free(res);
  }
  free(s), free(ds), free(tau), free(y), free(yd), free(ydd), free(pp), free(pm), free(y2);
  free(v2);
  fmb_data_free(d);
  fmb_data_free(dz);
  return worst;
}

#endif
