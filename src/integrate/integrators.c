/* Explicit one-step integrators on a generic right-hand side f(t, y) (SUNDIALS' callback
 * shape): Runge-Kutta-Gill exactly as eq. 110-111, and classical RK4. Workspace is
 * allocated by fmb_stepper_create; a step allocates nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/flexmb.h"
#include "engine/model_internal.h"
#include "engine/euler_guard.h"

struct fmb_stepper {
  fmb_method method;
  int n;
  double *k0, *k1, *k2, *k3, *ytmp;
};

fmb_stepper *fmb_stepper_create(fmb_method method, int n) {
  if (method != FMB_METHOD_GILL && method != FMB_METHOD_RK4)
    return NULL;
  fmb_stepper *s = calloc(1, sizeof *s);
  if (!s)
    return NULL;
  s->method = method;
  s->n = n;
  size_t sz = (size_t)(n > 0 ? n : 1);
  s->k0 = calloc(sz, sizeof(double));
  s->k1 = calloc(sz, sizeof(double));
  s->k2 = calloc(sz, sizeof(double));
  s->k3 = calloc(sz, sizeof(double));
  s->ytmp = calloc(sz, sizeof(double));
  if (!s->k0 || !s->k1 || !s->k2 || !s->k3 || !s->ytmp) {
    fmb_stepper_free(s);
    return NULL;
  }
  return s;
}

void fmb_stepper_free(fmb_stepper *s) {
  if (!s)
    return;
  free(s->k0);
  free(s->k1);
  free(s->k2);
  free(s->k3);
  free(s->ytmp);
  free(s);
}

const char *fmb_method_name(fmb_method m) {
  switch (m) {
  case FMB_METHOD_GILL:
    return "gill";
  case FMB_METHOD_RK4:
    return "rk4";
  case FMB_METHOD_CVODE_BDF:
    return "cvode-bdf";
  case FMB_METHOD_CVODE_ADAMS:
    return "cvode-adams";
  case FMB_METHOD_ARKODE_ERK:
    return "arkode-erk";
  case FMB_METHOD_ARKODE_DIRK:
    return "arkode-dirk";
  }
  return "unknown";
}

int fmb_method_from_name(const char *name, fmb_method *method) {
  for (int k = FMB_METHOD_GILL; k <= FMB_METHOD_ARKODE_DIRK; k++)
    if (name && !strcmp(name, fmb_method_name((fmb_method)k))) {
      *method = (fmb_method)k;
      return 1;
    }
  return 0;
}

/* eq. 110-111 */
static int gill_step(fmb_stepper *s, fmb_rhs_fn f, void *user, double t, double h, double *y) {
  const double r2 = sqrt(2.0);
  int n = s->n, rc;
  double *k0 = s->k0, *k1 = s->k1, *k2 = s->k2, *k3 = s->k3, *yt = s->ytmp;
  if ((rc = f(t, y, k0, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + 0.5 * k0[i] * h;
  if ((rc = f(t + 0.5 * h, yt, k1, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + (r2 - 1.0) / 2.0 * k0[i] * h + (2.0 - r2) / 2.0 * k1[i] * h;
  if ((rc = f(t + 0.5 * h, yt, k2, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] - r2 / 2.0 * k1[i] * h + (2.0 + r2) / 2.0 * k2[i] * h;
  if ((rc = f(t + h, yt, k3, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    y[i] += (k0[i] + (2.0 - r2) * k1[i] + (2.0 + r2) * k2[i] + k3[i]) * h / 6.0;
  return 0;
}

static int rk4_step(fmb_stepper *s, fmb_rhs_fn f, void *user, double t, double h, double *y) {
  int n = s->n, rc;
  double *k0 = s->k0, *k1 = s->k1, *k2 = s->k2, *k3 = s->k3, *yt = s->ytmp;
  if ((rc = f(t, y, k0, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + 0.5 * h * k0[i];
  if ((rc = f(t + 0.5 * h, yt, k1, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + 0.5 * h * k1[i];
  if ((rc = f(t + 0.5 * h, yt, k2, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + h * k2[i];
  if ((rc = f(t + h, yt, k3, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    y[i] += h / 6.0 * (k0[i] + 2.0 * k1[i] + 2.0 * k2[i] + k3[i]);
  return 0;
}

int fmb_stepper_step(fmb_stepper *s, fmb_rhs_fn f, void *user, double t, double h, double *y) {
  return s->method == FMB_METHOD_GILL ? gill_step(s, f, user, t, h, y)
                                      : rk4_step(s, f, user, t, h, y);
}

/* The multibody right-hand side in the generic shape. */
typedef struct {
  const fmb_model *m;
  fmb_data *d;
  fmb_error *err;
} mb_ctx;

static int mb_rhs(double t, const double *y, double *ydot, void *user) {
  mb_ctx *c = user;
  return fmb_forward(c->m, c->d, t, y, ydot, c->err) == FMB_OK ? 0 : -1;
}

/* cos(beta) changing sign between two states means the attitude passed through
 * beta = +-pi/2 (eq. 18 singular), which is not tolerated */

fmb_status fmb_step(const fmb_model *m, fmb_data *d, fmb_stepper *s, double h, fmb_error *err) {
  fmb_status st = fmb_data_check_model(m, d, "fmb_step", err);
  if (st != FMB_OK)
    return st;
  mb_ctx c = {m, d, err};
  /* step a copy so that a failed step leaves the last good state in d */
  double *y = d->scratch_state;
  for (int i = 0; i < m->nstate; i++)
    y[i] = d->state[i];
  if (fmb_stepper_step(s, mb_rhs, &c, d->t, h, y) != 0)
    return err ? err->status : FMB_ERR_NUMERIC;
  /* a step may jump over the Euler-angle singularity band */
  if ((st = fmb_euler_band_check(m, d->state, y, d->t + h, err)) != FMB_OK)
    return st;
  for (int i = 0; i < m->nstate; i++)
    d->state[i] = y[i];
  d->t += h;
  return FMB_OK;
}
