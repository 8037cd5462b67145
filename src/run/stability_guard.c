/* The stability guard of the fixed-step integrators. Explicit RK4 and Gill are stable for
 * |lambda| dt below 2 sqrt 2 = 2.83 on the imaginary axis (FMB_RK4_IMAG_LIMIT); an undamped
 * vibration of frequency omega has lambda = +-i omega, so omega dt must stay below that
 * (opt->max_omega_dt, 2.5 by default). On a free-floating base a wing vibrates against the rest of
 * the system, so the coupled system's highest frequency is higher than the highest cantilever mode
 * (25 % higher for 5 modes per wing, docs/verification.md): the guard checks both.
 * fmb_step_limits_eval (flexmb/run.h) gives the same frequencies and the largest steps, for `flexmb
 * info` and C users; the guard takes its coupled frequency from there. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/model_internal.h"
#include "flexmb/run.h"
#include "run/stability_guard.h"
#include "util/errors.h"

/* LAPACK: generalized symmetric-definite eigenproblem A x = lambda B x */
void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a,
            const int *lda, double *b, const int *ldb, double *w, double *work, const int *lwork,
            int *info);

/* Largest eigenvalue of K x = lambda Z x (both ny x ny, overwritten); 0 if LAPACK fails. */
static double largest_generalized_eigenvalue(int ny, double *K, double *Z, double *lam) {
  int itype = 1, info = 0, lwork = -1;
  double wq;
  dsygv_(&itype, "N", "U", &ny, K, &ny, Z, &ny, lam, &wq, &lwork, &info);
  lwork = (int)wq;
  double *work = info == 0 ? malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1)) : NULL;
  double top = 0;
  if (work)
    dsygv_(&itype, "N", "U", &ny, K, &ny, Z, &ny, lam, work, &lwork, &info);
  if (work && info == 0)
    top = lam[ny - 1];
  free(work);
  return top;
}

fmb_status fmbi_coupled_omega_max(const fmb_model *m, const fmb_options *opt, const double *state,
                                  double *omega_max, fmb_error *err) {
  int ny = m->ny, nmodes = 0;
  *omega_max = 0;
  for (int b = 0; b < m->n; b++)
    nmodes += m->body[b].nmodes;
  if (nmodes == 0)
    return FMB_OK;
  size_t nn = (size_t)ny * (size_t)ny;
  double *K = calloc(2 * nn + (size_t)ny, sizeof(double));
  fmb_data *d = fmb_data_create(m, opt, err);
  if (!K || !d) {
    free(K);
    fmb_data_free(d);
    return d ? fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory") : err->status;
  }
  double *Z = K + nn, *lam = Z + nn;
  fmb_status st = fmb_mass_matrix_eval(m, d, 0.0, state, err);
  if (st == FMB_OK) {
    memcpy(Z, fmb_data_Z(d), sizeof(double) * nn);
    for (int b = 0; b < m->n; b++) {
      int a0 = m->hinge[b].yoff + fmb_model_hinge_ny(m, b) - m->body[b].nmodes;
      for (int k = 0; k < m->body[b].nmodes; k++)
        K[(size_t)(a0 + k) * (size_t)ny + (size_t)(a0 + k)] =
            m->body[b].omega[k] * m->body[b].omega[k];
    }
    *omega_max = sqrt(fmax(largest_generalized_eigenvalue(ny, K, Z, lam), 0.0));
  }
  free(K);
  fmb_data_free(d);
  return st;
}

fmb_status fmb_step_limits_eval(const fmb_model *m, const fmb_options *opt, const double *state,
                                fmb_step_limits *lim, fmb_error *err) {
  fmb_options def;
  if (!opt) {
    fmb_options_default(&def);
    opt = &def;
  }
  memset(lim, 0, sizeof *lim);
  lim->omega_mode_max = m->omega_max;
  lim->max_omega_dt = opt->max_omega_dt;
  lim->dt_max_stable = lim->dt_max_guard = INFINITY;
  fmb_status st = fmbi_coupled_omega_max(m, opt, state, &lim->omega_max, err);
  if (st != FMB_OK)
    return st;
  /* lambda = +-i omega: stable while omega dt stays inside the imaginary-axis interval */
  lim->f_max_hz = lim->omega_max / (2 * M_PI);
  double w = fmax(lim->omega_max, lim->omega_mode_max);
  if (lim->omega_max > 0)
    lim->dt_max_stable = FMB_RK4_IMAG_LIMIT / lim->omega_max;
  if (w > 0)
    lim->dt_max_guard = opt->max_omega_dt / w;
  return FMB_OK;
}

fmb_status fmbi_stability_guard(const fmb_model *m, const fmb_options *opt, const double *state,
                                double dt, const char *file, fmb_error *err) {
  double lim = opt->max_omega_dt;
  for (int b = 0; b < m->n; b++)
    for (int k = 0; k < m->body[b].nmodes; k++) {
      double w = m->body[b].omega[k];
      if (w * dt > lim)
        return fmb_errorf(err, FMB_ERR_INPUT, file, 0, m->body[b].name,
                          "dt = %g s is too large for mode %d of %s (%.4g Hz): omega*dt = %.3g "
                          "exceeds %.3g, where the explicit integrator goes unstable; use dt <= "
                          "%.3g s (the highest mode of the model, %.4g Hz) or fewer modes",
                          dt, k + 1, m->body[b].name, w / (2 * M_PI), w * dt, lim,
                          lim / m->omega_max, m->omega_max / (2 * M_PI));
    }
  if (!(m->omega_max > 0))
    return FMB_OK;
  fmb_step_limits sl;
  fmb_status st = fmb_step_limits_eval(m, opt, state, &sl, err);
  if (st != FMB_OK)
    return st;
  double wc = sl.omega_max;
  if (wc * dt > lim)
    return fmb_errorf(err, FMB_ERR_INPUT, file, 0, "dt",
                      "dt = %g s is too large for the highest vibration of the coupled system "
                      "(%.4g Hz at the initial state; the highest cantilever mode is %.4g Hz): "
                      "omega*dt = %.3g exceeds %.3g, where the explicit integrator goes "
                      "unstable; use dt <= %.3g s or fewer modes",
                      dt, sl.f_max_hz, m->omega_max / (2 * M_PI), wc * dt, lim, lim / wc);
  return FMB_OK;
}
