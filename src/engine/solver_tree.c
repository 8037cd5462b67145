/* L^T D L factorization and solve of a matrix with tree sparsity (Featherstone, Rigid Body
 * Dynamics Algorithms, §6.5): A_ij != 0 only when i is an ancestor of j or j of i in the
 * coordinate tree lambda (lambda[i] < i, -1 at a root). The factorization touches only
 * those entries, so there is no fill-in outside ancestor pairs; the cost is
 * O(sum over coordinates of depth^2), against n^3/6 for a dense factorization.
 * For Z of eq. 95 the coordinate tree chains the coordinates of each hinge below the last
 * coordinate of its parent hinge. The ancestor chain of each coordinate is walked from a
 * precomputed index list (anc[anc_off[k] ..], nearest first), so that the inner loops have
 * no dependence on loads of lambda. */
#include <math.h>
#include <string.h>

#include "flexmb/flexmb.h"
#include "engine/solver_tree.h"

fmb_status fmbi_tree_ldl_solve(int n, const int *anc_off, const int *anc, const double *A,
                               const double *b, double *x, double *H) {
  memcpy(H, A, sizeof(double) * (size_t)n * (size_t)n);
  double amax = 0;
  for (int k = 0; k < n; k++)
    if (H[k * n + k] > amax)
      amax = H[k * n + k];
  /* factor: H = L^T D L, L unit lower triangular stored below the diagonal */
  for (int k = n - 1; k >= 0; k--) {
    double *Hk = H + (size_t)k * n;
    double hkk = Hk[k];
    if (!(hkk > amax * 1e-15) || !isfinite(hkk))
      return FMB_ERR_NUMERIC;
    const int *ak = anc + anc_off[k];
    int na = anc_off[k + 1] - anc_off[k];
    for (int q = 0; q < na; q++) {
      int i = ak[q];
      double a = Hk[i] / hkk;
      double *Hi = H + (size_t)i * n;
      /* ancestors of i are ak[q+1 ..]: the chain of k continues through i */
      Hi[i] -= a * Hk[i];
      for (int p = q + 1; p < na; p++)
        Hi[ak[p]] -= a * Hk[ak[p]];
      Hk[i] = a;
    }
  }
  /* L^T y = b; y = D^-1 y; L x = y */
  memcpy(x, b, sizeof(double) * (size_t)n);
  for (int k = n - 1; k >= 0; k--) {
    const double *Hk = H + (size_t)k * n;
    double xk = x[k];
    for (int q = anc_off[k]; q < anc_off[k + 1]; q++)
      x[anc[q]] -= Hk[anc[q]] * xk;
  }
  for (int k = 0; k < n; k++)
    x[k] /= H[(size_t)k * n + k];
  for (int k = 0; k < n; k++) {
    const double *Hk = H + (size_t)k * n;
    double s = x[k];
    for (int q = anc_off[k]; q < anc_off[k + 1]; q++)
      s -= Hk[anc[q]] * x[anc[q]];
    x[k] = s;
  }
  return FMB_OK;
}

/* Public form: builds the ancestor lists in the workspace. work: n*n + n + 1 + n*(n+1)/2
 * doubles' worth of space (see flexmb.h). */
fmb_status fmb_solve_tree(int n, const int *lambda, const double *A, const double *b, double *x,
                          double *work) {
  double *H = work;
  int *anc_off = (int *)(work + (size_t)n * n);
  int *anc = anc_off + n + 1;
  int off = 0;
  for (int k = 0; k < n; k++) {
    anc_off[k] = off;
    for (int i = lambda[k]; i >= 0; i = lambda[i])
      anc[off++] = i;
  }
  anc_off[n] = off;
  return fmbi_tree_ldl_solve(n, anc_off, anc, A, b, x, H);
}
