/* Cholesky solve of Z ÿ = z̄ (Z = G^T M G is symmetric positive definite, eq. 95), with
 * LAPACK's dpotrf/dpotrs. A row-major symmetric matrix is its own column-major form. */
#include <string.h>

#include "flexmb/flexmb.h"

extern void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info);
extern void dpotrs_(const char *uplo, const int *n, const int *nrhs, const double *a,
                    const int *lda, double *b, const int *ldb, int *info);

fmb_status fmb_solve_cholesky(int n, const double *A, const double *b, double *x, double *work) {
  int info = 0, one = 1;
  memcpy(work, A, sizeof(double) * (size_t)n * (size_t)n);
  dpotrf_("L", &n, work, &n, &info);
  if (info != 0)
    return FMB_ERR_NUMERIC;
  memcpy(x, b, sizeof(double) * (size_t)n);
  dpotrs_("L", &n, &one, work, &n, x, &n, &info);
  return info == 0 ? FMB_OK : FMB_ERR_NUMERIC;
}
