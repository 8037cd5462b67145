/* The fastest rate of the linearized motion, inputs included (joint controllers, contact):
 * the eigenvalues lambda of the Jacobian of x' = f(t, x), x = [y; ẏ] (positions, nq of them
 * with a quaternion per quaternion hinge, and ny rates),
 *     J = [ d y'/d y   d y'/d ẏ ]     (y' = ẏ, or ½ (0, omega) ⊗ q for a quaternion)
 *         [ d ÿ /d y   d ÿ /d ẏ ],
 * by one-sided differences of the forward dynamics (nq + ny evaluations). A quaternion's
 * direction off the unit sphere adds an eigenvalue near 0, which changes nothing. An explicit
 * Runge-Kutta step is stable for |lambda| dt below about 2.8 on the imaginary axis and 2.78
 * on the negative real axis: a stiff controller or a fast rotation shows here before the
 * run, where the modal guard (stability_guard.c) sees only the elastic vibration. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/model_internal.h"
#include "run/linear_rate.h"
#include "util/errors.h"

/* LAPACK: eigenvalues of a general matrix */
void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda,
            double *wr, double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr,
            double *work, const int *lwork, int *info);

/* The largest |lambda| of the n x n matrix J (column-major, overwritten); -1 if LAPACK fails. */
static double spectral_radius(int n, double *J, double *wr, double *wi) {
  int lwork = -1, info = 0, one = 1;
  double wq, dummy;
  dgeev_("N", "N", &n, J, &n, wr, wi, &dummy, &one, &dummy, &one, &wq, &lwork, &info);
  lwork = (int)wq;
  double *work = info == 0 ? malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1)) : NULL;
  if (!work)
    return -1;
  dgeev_("N", "N", &n, J, &n, wr, wi, &dummy, &one, &dummy, &one, work, &lwork, &info);
  free(work);
  if (info != 0)
    return -1;
  double rho = 0;
  for (int i = 0; i < n; i++)
    rho = fmax(rho, hypot(wr[i], wi[i]));
  return rho;
}

/* J column by column (column-major), by one-sided differences of f. */
static fmb_status jacobian(const fmb_model *m, fmb_data *d, double t, int n, double *J, double *x,
                           double *f0, double *f1, fmb_error *err) {
  fmb_status st = fmb_forward(m, d, t, x, f0, err);
  for (int i = 0; i < n && st == FMB_OK; i++) {
    double xi = x[i], h = 1e-7 * fmax(1.0, fabs(xi));
    x[i] = xi + h;
    st = fmb_forward(m, d, t, x, f1, err);
    x[i] = xi;
    for (int r = 0; r < n && st == FMB_OK; r++)
      J[(size_t)i * n + r] = (f1[r] - f0[r]) / h;
  }
  return st;
}

fmb_status fmb_linear_rate_max(const fmb_model *m, fmb_data *d, double t, const double *state,
                               double *rate, fmb_error *err) {
  int n = fmb_model_nq(m) + m->ny, ns = m->nstate;
  *rate = 0;
  size_t nn = (size_t)n * (size_t)n;
  double *J = calloc(nn + 2 * (size_t)n + 3 * (size_t)ns, sizeof(double));
  if (!J)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  double *wr = J + nn, *wi = wr + n, *x = wi + n, *f0 = x + ns, *f1 = f0 + ns;
  memcpy(x, state, sizeof(double) * (size_t)ns);
  fmb_status st = jacobian(m, d, t, n, J, x, f0, f1, err);
  if (st == FMB_OK)
    *rate = fmax(spectral_radius(n, J, wr, wi), 0.0);
  free(J);
  return st;
}
