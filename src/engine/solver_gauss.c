/* Complete-pivot Gaussian elimination with iterative refinement (§4.1.2, steps (1)-(6)).
 * The matrix is factored once, P A Q = L U with row and column pivoting on the largest
 * remaining entry; each refinement reuses the factors. The residual R = b - A x is
 * accumulated in long double so that refinement actually recovers accuracy. */
#include <math.h>
#include <string.h>

#include "engine/stages.h"
#include "flexmb/flexmb.h"
#include "util/errors.h"

/* In-place LU with complete pivoting: LU (n x n) row-major, rp/cp permutations.
 * Returns 0, or -1 if the largest remaining pivot is zero or non-finite. */
static int lu_complete(int n, double *LU, int *rp, int *cp) {
  double amax = 0;
  for (int i = 0; i < n * n; i++)
    if (fabs(LU[i]) > amax)
      amax = fabs(LU[i]);
  if (!(amax > 0) || !isfinite(amax))
    return -1;
  for (int i = 0; i < n; i++)
    rp[i] = cp[i] = i;
  for (int k = 0; k < n; k++) {
    int pr = k, pc = k;
    double best = -1;
    for (int i = k; i < n; i++)
      for (int j = k; j < n; j++) {
        double v = fabs(LU[i * n + j]);
        if (v > best)
          best = v, pr = i, pc = j;
      }
    /* a pivot at round-off level relative to the matrix means numerical singularity */
    if (!(best > amax * 1e-15 * n))
      return -1;
    if (pr != k) {
      for (int j = 0; j < n; j++) {
        double t = LU[k * n + j];
        LU[k * n + j] = LU[pr * n + j];
        LU[pr * n + j] = t;
      }
      int t = rp[k];
      rp[k] = rp[pr];
      rp[pr] = t;
    }
    if (pc != k) {
      for (int i = 0; i < n; i++) {
        double t = LU[i * n + k];
        LU[i * n + k] = LU[i * n + pc];
        LU[i * n + pc] = t;
      }
      int t = cp[k];
      cp[k] = cp[pc];
      cp[pc] = t;
    }
    double piv = LU[k * n + k];
    for (int i = k + 1; i < n; i++) {
      double l = LU[i * n + k] / piv;
      LU[i * n + k] = l;
      if (l != 0.0)
        for (int j = k + 1; j < n; j++)
          LU[i * n + j] -= l * LU[k * n + j];
    }
  }
  return 0;
}

/* x = A^{-1} b from the factors; tmp has n entries. */
static void lu_solve(int n, const double *LU, const int *rp, const int *cp, const double *b,
                     double *x, double *tmp) {
  for (int i = 0; i < n; i++) {
    double s = b[rp[i]];
    for (int j = 0; j < i; j++)
      s -= LU[i * n + j] * tmp[j];
    tmp[i] = s;
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = tmp[i];
    for (int j = i + 1; j < n; j++)
      s -= LU[i * n + j] * tmp[j];
    tmp[i] = s / LU[i * n + i];
  }
  for (int i = 0; i < n; i++)
    x[cp[i]] = tmp[i];
}

/* A failure leaves in work[0] (the factors are of no use then) the last relative correction
 * max|dx|/(1+|x|) the refinement reached, or -1 when the matrix is singular: what
 * fmbi_solve_gauss_error reports. */
static fmb_status gauss_fail(double *work, double reached) {
  work[0] = reached;
  return FMB_ERR_NUMERIC;
}

fmb_status fmbi_solve_gauss_error(fmb_error *err, double t, const double *work, int iters,
                                  double eps) {
  double r = work[0];
  if (r < 0)
    return fmbi_errorf_at(err, FMB_ERR_NUMERIC, t, "Z",
                          "Z is singular: complete-pivot Gauss (§4.1.2) found no pivot above "
                          "round-off in its remaining columns");
  if (!isfinite(r))
    return fmbi_errorf_at(err, FMB_ERR_NUMERIC, t, "Z",
                          "refinement diverged: the correction became non-finite after %d "
                          "iterations (complete-pivot Gauss, §4.1.2)",
                          iters);
  return fmbi_errorf_at(err, FMB_ERR_NUMERIC, t, "Z",
                        "refinement did not converge: residual %.3g after %d iterations, eps %.3g "
                        "(complete-pivot Gauss, §4.1.2; the residual is the last correction "
                        "max|dx|/(1+|x|), which round-off keeps near 1e-16 times the condition "
                        "of Z: raise refine_epsilon)",
                        r, iters, eps);
}

fmb_status fmb_solve_gauss(int n, const double *A, const double *b, double *x, double eps,
                           int max_iter, double *work, int *iwork, int *iters) {
  double *LU = work, *R = work + (size_t)n * n, *dx = R + n, *tmp = dx + n;
  int *rp = iwork, *cp = iwork + n;
  if (iters)
    *iters = 0;
  memcpy(LU, A, sizeof(double) * (size_t)n * (size_t)n);
  if (lu_complete(n, LU, rp, cp) != 0)
    return gauss_fail(work, -1.0);
  lu_solve(n, LU, rp, cp, b, x, tmp); /* step (1) */
  double last = NAN;
  for (int it = 1; it <= max_iter; it++) {
    for (int i = 0; i < n; i++) { /* step (2) */
      long double s = b[i];
      for (int j = 0; j < n; j++)
        s -= (long double)A[i * n + j] * x[j];
      R[i] = (double)s;
    }
    lu_solve(n, LU, rp, cp, R, dx, tmp); /* step (3) */
    double delta = 0;
    for (int i = 0; i < n; i++) { /* steps (4), (5) */
      x[i] += dx[i];
      double q = fabs(dx[i]) / (1.0 + fabs(x[i]));
      if (!(q <= delta))
        delta = q;
    }
    if (iters)
      *iters = it;
    if (delta < eps)
      return FMB_OK;
    if (!isfinite(delta))
      return gauss_fail(work, delta);
    last = delta;
  }
  return gauss_fail(work, last);
}
