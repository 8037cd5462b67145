/* The fixed-step integrators on a generic right-hand side f(t, y) (SUNDIALS' callback
 * shape): Runge-Kutta-Gill exactly as eq. 110-111, and classical RK4. Their content is the
 * stage workspace, allocated once at creation; a step allocates nothing. */
#include <math.h>
#include <stdlib.h>

#include "integrate/stepper.h"
#include "util/errors.h"

typedef struct fixed {
  fmb_method method;
  int n;
  fmb_stepper_options opt;
  double *k0, *k1, *k2, *k3, *ytmp, *ywork; /* ywork: an advance of several steps */
  long steps, rhs_evals;
  double last_h;
} fixed;

static void fixed_free(void *content) {
  fixed *s = content;
  if (!s)
    return;
  free(s->k0);
  free(s);
}

void *fmbi_fixed_create(fmb_method method, int n, const fmb_stepper_options *opt) {
  fixed *s = calloc(1, sizeof *s);
  if (!s)
    return NULL;
  s->method = method;
  s->n = n;
  s->opt = *opt;
  size_t sz = (size_t)(n > 0 ? n : 1);
  if (!(s->k0 = calloc(6 * sz, sizeof(double)))) {
    fixed_free(s);
    return NULL;
  }
  s->k1 = s->k0 + sz;
  s->k2 = s->k1 + sz;
  s->k3 = s->k2 + sz;
  s->ytmp = s->k3 + sz;
  s->ywork = s->ytmp + sz;
  return s;
}

/* eq. 110-111 */
static int gill_step(fixed *s, fmb_rhs_fn f, void *user, double t, double h, double *y) {
  const double r2 = sqrt(2.0);
  int n = s->n, rc;
  double *k0 = s->k0, *k1 = s->k1, *k2 = s->k2, *k3 = s->k3, *yt = s->ytmp;
  s->rhs_evals++;
  if ((rc = f(t, y, k0, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + 0.5 * k0[i] * h;
  s->rhs_evals++;
  if ((rc = f(t + 0.5 * h, yt, k1, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + (r2 - 1.0) / 2.0 * k0[i] * h + (2.0 - r2) / 2.0 * k1[i] * h;
  s->rhs_evals++;
  if ((rc = f(t + 0.5 * h, yt, k2, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] - r2 / 2.0 * k1[i] * h + (2.0 + r2) / 2.0 * k2[i] * h;
  s->rhs_evals++;
  if ((rc = f(t + h, yt, k3, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    y[i] += (k0[i] + (2.0 - r2) * k1[i] + (2.0 + r2) * k2[i] + k3[i]) * h / 6.0;
  return 0;
}

static int rk4_step(fixed *s, fmb_rhs_fn f, void *user, double t, double h, double *y) {
  int n = s->n, rc;
  double *k0 = s->k0, *k1 = s->k1, *k2 = s->k2, *k3 = s->k3, *yt = s->ytmp;
  s->rhs_evals++;
  if ((rc = f(t, y, k0, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + 0.5 * h * k0[i];
  s->rhs_evals++;
  if ((rc = f(t + 0.5 * h, yt, k1, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + 0.5 * h * k1[i];
  s->rhs_evals++;
  if ((rc = f(t + 0.5 * h, yt, k2, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    yt[i] = y[i] + h * k2[i];
  s->rhs_evals++;
  if ((rc = f(t + h, yt, k3, user)) != 0)
    return rc;
  for (int i = 0; i < n; i++)
    y[i] += h / 6.0 * (k0[i] + 2.0 * k1[i] + 2.0 * k2[i] + k3[i]);
  return 0;
}

int fmbi_fixed_step(void *content, fmb_rhs_fn f, void *user, double t, double h, double *y) {
  fixed *s = content;
  int rc =
      s->method == FMB_METHOD_GILL ? gill_step(s, f, user, t, h, y) : rk4_step(s, f, user, t, h, y);
  if (rc == 0) {
    s->steps++;
    s->last_h = h;
  }
  return rc;
}

fmb_status fmbi_fixed_substeps(const fmb_stepper_options *opt, double dt, long *k, double *h,
                               fmb_error *err) {
  *k = 1, *h = dt;
  if (!(opt->max_step > 0) || fabs(dt) <= opt->max_step)
    return FMB_OK;
  double n = ceil(fabs(dt) / opt->max_step);
  if (n > (double)opt->max_steps)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "max_steps",
                      "advancing %g s in steps of at most max_step = %g s takes %.0f steps, more "
                      "than max_steps = %ld",
                      dt, opt->max_step, n, opt->max_steps);
  *k = (long)n, *h = dt / n;
  return FMB_OK;
}

/* One step of t_out - t, or k equal steps on a copy (y unchanged on failure). */
static fmb_status fixed_advance(void *content, fmb_rhs_fn f, void *user, double t, double t_out,
                                double *y, fmb_error *err) {
  fixed *s = content;
  long k;
  double h;
  fmb_status st = fmbi_fixed_substeps(&s->opt, t_out - t, &k, &h, err);
  if (st != FMB_OK)
    return st;
  double *w = k == 1 ? y : s->ywork;
  for (int i = 0; w != y && i < s->n; i++)
    w[i] = y[i];
  for (long i = 0; i < k; i++) {
    double ti = t + (double)i * h;
    int rc = fmbi_fixed_step(s, f, user, ti, h, w);
    if (rc != 0)
      return fmbi_errorf_at(err, FMB_ERR_NUMERIC, ti, "integrator",
                            "%s: the right-hand side returned %d in the step from t = %.9g s",
                            fmb_method_name(s->method), rc, ti);
  }
  for (int i = 0; w != y && i < s->n; i++)
    y[i] = w[i];
  return FMB_OK;
}

static void fixed_reset(void *content) {
  (void)content; /* a one-step method keeps no history */
}

static void fixed_get_stats(const void *content, fmb_stepper_stats *st) {
  const fixed *s = content;
  st->steps = s->steps;
  st->rhs_evals = s->rhs_evals;
  st->last_step = s->last_h;
}

const fmbi_stepper_ops fmbi_fixed_ops = {fixed_advance, fixed_reset, fixed_get_stats, fixed_free};
