/* The velocity and acceleration recursions (eq. 46-54, 70-80) against central finite
 * differences of the positions: v = dr/dt, w~ = dA/dt A^T and dV/dt = G ÿ + g^ along
 * y(t) = y + ẏ t + ÿ t^2/2, on random states (scales qs, vs). Worst relative errors out. */
#ifndef FLEXMB_TESTKINEMATICS_H
#define FLEXMB_TESTKINEMATICS_H
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/model_internal.h"
#include "engine/stages.h"
#include "testmodels.h"
#include "testutil.h"
#include "util/vec3.h"

static inline void tk_check_recursions(const fmb_model *m, double qs, double vs, double *wv,
                                       double *ww, double *wa) {
  /* G and g^ of eq. 79-80 are formed by the term-by-term assembly */
  fmb_options o;
  fmb_options_default(&o);
  o.assembly = FMB_ASSEMBLY_JOURDAIN;
  fmb_data *d = fmb_data_create(m, &o, NULL);
  int ny = m->ny, n = m->n, nv = m->nvel, ns = m->nstate;
  double *s = calloc((size_t)ns, 8), *ds = calloc((size_t)ns, 8), *ydd = calloc((size_t)ny, 8);
  double *yy = calloc((size_t)ny, 8), *vv = calloc((size_t)ny, 8), *V0 = calloc((size_t)nv, 8);
  double *acc = calloc((size_t)nv, 8), *Vp = calloc((size_t)nv, 8), *Vm = calloc((size_t)nv, 8);
  double *rp = calloc(3 * (size_t)n, 8), *rm = calloc(3 * (size_t)n, 8);
  double *Ap = calloc(9 * (size_t)n, 8), *Am = calloc(9 * (size_t)n, 8);
  double *A0 = calloc(9 * (size_t)n, 8);
  *wv = *ww = *wa = 0;
  fmb_error err;
  for (int tr = 0; tr < 5; tr++) {
    tm_random_state(m, s, qs, vs);
    for (int i = 0; i < ny; i++)
      ydd[i] = tm_rand();
    CHECK(fmb_forward(m, d, 0, s, ds, &err) == FMB_OK);
    memcpy(V0, d->V, sizeof(double) * (size_t)nv);
    memcpy(A0, d->A, sizeof(double) * 9 * (size_t)n);
    for (int j = 0; j < n; j++) {
      const fmbi_body *b = &m->body[j];
      for (int r = 0; r < b->dim; r++) {
        double a = d->ghat[b->voff + r];
        for (int c = 0; c < m->ncol[j]; c++)
          a += d->G[m->goff[j] + r * m->ncol[j] + c] * ydd[m->cols[m->col_off[j] + c]];
        acc[b->voff + r] = a;
      }
    }
    double h = 1e-5;
    for (int sg = -1; sg <= 1; sg += 2) {
      for (int i = 0; i < ny; i++) {
        yy[i] = s[i] + sg * h * s[ny + i] + 0.5 * h * h * ydd[i];
        vv[i] = s[ny + i] + sg * h * ydd[i];
      }
      fmbi_stage_kinematics(m, d, yy, vv, 0, &err);
      memcpy(sg > 0 ? Vp : Vm, d->V, sizeof(double) * (size_t)nv);
      memcpy(sg > 0 ? rp : rm, d->r, sizeof(double) * 3 * (size_t)n);
      memcpy(sg > 0 ? Ap : Am, d->A, sizeof(double) * 9 * (size_t)n);
    }
    for (int j = 0; j < n; j++) {
      const fmbi_body *b = &m->body[j];
      for (int r = 0; r < 3; r++) { /* v = dr/dt */
        double fd = (rp[3 * j + r] - rm[3 * j + r]) / (2 * h);
        *wv = fmax(*wv, fabs(fd - V0[b->voff + r]) / (1 + fabs(fd)));
      }
      double dA[9], W[9]; /* w~ = dA/dt A^T */
      for (int q = 0; q < 9; q++)
        dA[q] = (Ap[9 * j + q] - Am[9 * j + q]) / (2 * h);
      m3_mul_bt(W, dA, A0 + 9 * j);
      double w[3] = {W[7], W[2], W[3]};
      for (int r = 0; r < 3; r++)
        *ww = fmax(*ww, fabs(w[r] - V0[b->voff + 3 + r]) / (1 + fabs(w[r])));
      for (int r = 0; r < b->dim; r++) { /* dV/dt = G ÿ + g^ (eq. 77) */
        double fd = (Vp[b->voff + r] - Vm[b->voff + r]) / (2 * h);
        *wa = fmax(*wa, fabs(fd - acc[b->voff + r]) / (1 + fabs(fd)));
      }
    }
  }
  free(s), free(ds), free(ydd), free(yy), free(vv), free(V0), free(acc), free(Vp), free(Vm);
  free(rp), free(rm), free(Ap), free(Am), free(A0);
  fmb_data_free(d);
}
#endif
