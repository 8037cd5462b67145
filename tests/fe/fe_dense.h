/* A small dense assembler and eigen-solver for the element tests (tests/fe/test_fe_elem3d.c):
 * six DOFs per node, K and M dense (a few hundred DOFs), constrained DOFs dropped, DOFs
 * without mass condensed statically (exact for massless DOFs), then LAPACK dsygv. */
#ifndef FLEXMB_FE_DENSE_H
#define FLEXMB_FE_DENSE_H
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe/fe_elem3d.h"

void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w,
            double *work, const int *lwork, int *info);
void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a,
            const int *lda, double *b, const int *ldb, double *w, double *work, const int *lwork,
            int *info);
void dgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b,
            const int *ldb, int *info);
void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info);
void dpotrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda,
             double *b, const int *ldb, int *info);

typedef struct fe_dense {
  int n;                /* 6 nodes */
  double *K, *M;        /* n x n, symmetric */
  unsigned char *fixed; /* [n] 1: constrained */
} fe_dense;

static inline int fe_dense_init(fe_dense *d, int n_nodes) {
  d->n = 6 * n_nodes;
  size_t nn = (size_t)d->n * (size_t)d->n;
  d->K = calloc(nn, sizeof(double));
  d->M = calloc(nn, sizeof(double));
  d->fixed = calloc((size_t)d->n, 1);
  return d->K && d->M && d->fixed ? 0 : -1;
}

static inline void fe_dense_free(fe_dense *d) {
  free(d->K), free(d->M), free(d->fixed);
  memset(d, 0, sizeof *d);
}

/* Scatter an element matrix Ke [6 nn][6 nn] over the nodes node[nn]. */
static inline void fe_dense_add(fe_dense *d, int nn, const int *node, const double *Ke) {
  int ne = 6 * nn;
  for (int a = 0; a < ne; a++)
    for (int b = 0; b < ne; b++)
      d->K[(6 * node[a / 6] + a % 6) * d->n + 6 * node[b / 6] + b % 6] += Ke[a * ne + b];
}

/* Lumped mass m at a node, and a rotary inertia rot (NULL: none). */
static inline void fe_dense_add_mass(fe_dense *d, int node, double m, const double rot[3][3]) {
  for (int k = 0; k < 3; k++)
    d->M[(6 * node + k) * d->n + 6 * node + k] += m;
  if (rot)
    for (int p = 0; p < 3; p++)
      for (int q = 0; q < 3; q++)
        d->M[(6 * node + 3 + p) * d->n + 6 * node + 3 + q] += rot[p][q];
}

static inline void fe_dense_fix(fe_dense *d, int node, unsigned mask) {
  for (int k = 0; k < 6; k++)
    if (mask >> k & 1u)
      d->fixed[6 * node + k] = 1;
}

/* K_mm - K_mr K_rr^-1 K_rm into Kc [nm][nm] (column-major = row-major, symmetric). */
static inline int fe_dense_condense(const fe_dense *d, const int *im, int nm, const int *ir, int nr,
                                    double *Kc) {
  double *Krr = malloc(sizeof(double) * (size_t)(nr > 0 ? nr * nr : 1));
  double *X = malloc(sizeof(double) * (size_t)(nr > 0 ? nr * nm : 1));
  int info = 0, n = d->n;
  for (int i = 0; i < nr; i++) {
    for (int j = 0; j < nr; j++)
      Krr[i + nr * j] = d->K[ir[i] * n + ir[j]];
    for (int j = 0; j < nm; j++)
      X[i + nr * j] = d->K[ir[i] * n + im[j]];
  }
  if (nr > 0) {
    dpotrf_("L", &nr, Krr, &nr, &info);
    if (info == 0)
      dpotrs_("L", &nr, &nm, Krr, &nr, X, &nr, &info);
  }
  for (int a = 0; a < nm && info == 0; a++)
    for (int b = 0; b < nm; b++) {
      double s = d->K[im[a] * n + im[b]];
      for (int i = 0; i < nr; i++)
        s -= d->K[im[a] * n + ir[i]] * X[i + nr * b];
      Kc[a * nm + b] = s;
    }
  free(Krr), free(X);
  return info;
}

/* Eigenvalues omega^2 (ascending) of the free DOFs into lambda[]; returns their count (the
 * free DOFs with mass), or -1 on a LAPACK failure. */
static inline int fe_dense_eigen(const fe_dense *d, double *lambda) {
  int n = d->n, nm = 0, nr = 0, info = 0;
  int *im = malloc(sizeof(int) * (size_t)n), *ir = malloc(sizeof(int) * (size_t)n);
  for (int i = 0; i < n; i++) {
    if (d->fixed[i])
      continue;
    int massless = 1, node0 = i - i % 6; /* M is block-diagonal by node */
    for (int j = node0; j < node0 + 6 && massless; j++)
      if (!d->fixed[j] && d->M[i * n + j] != 0.0)
        massless = 0;
    if (massless)
      ir[nr++] = i;
    else
      im[nm++] = i;
  }
  double *Kc = malloc(sizeof(double) * (size_t)nm * (size_t)nm);
  double *Mc = malloc(sizeof(double) * (size_t)nm * (size_t)nm);
  info = fe_dense_condense(d, im, nm, ir, nr, Kc);
  for (int a = 0; a < nm; a++)
    for (int b = 0; b < nm; b++)
      Mc[a * nm + b] = d->M[im[a] * n + im[b]];
  if (info == 0) {
    int one = 1, lwork = 8 * nm + 64;
    double *work = malloc(sizeof(double) * (size_t)lwork);
    dsygv_(&one, "N", "U", &nm, Kc, &nm, Mc, &nm, lambda, work, &lwork, &info);
    free(work);
  }
  free(im), free(ir), free(Kc), free(Mc);
  return info == 0 ? nm : -1;
}

/* An eigenvalue near lam refined on the whole (uncondensed) free system: three steps of
 * inverse iteration x <- (K - lam M)^-1 M x from a fixed start, then the Rayleigh quotient
 * x^T K x / x^T M x. Its rounding is that of K on the mode alone (a flat plate's bending mode
 * keeps exactly zero membrane components), unlike the dense reduction of the whole pencil,
 * whose rounding is relative to the stiffest DOFs. Returns lam if the solve fails. */
static inline double fe_dense_refine(const fe_dense *d, double lam) {
  int n = d->n, nf = 0, info = 0, one = 1;
  int *f = malloc(sizeof(int) * (size_t)n), *ipiv = malloc(sizeof(int) * (size_t)n);
  for (int i = 0; i < n; i++)
    if (!d->fixed[i])
      f[nf++] = i;
  double *A = malloc(sizeof(double) * (size_t)nf * (size_t)nf);
  double *x = malloc(sizeof(double) * (size_t)nf), *y = malloc(sizeof(double) * (size_t)nf);
  for (int a = 0; a < nf; a++)
    x[a] = 1.0 + 0.1 * ((a * 7919) % 13);
  double result = lam;
  for (int it = 0; it < 3 && info == 0; it++) {
    for (int a = 0; a < nf; a++) {
      y[a] = 0.0;
      for (int b = 0; b < nf; b++) {
        A[a + nf * b] = d->K[f[a] * n + f[b]] - lam * d->M[f[a] * n + f[b]];
        y[a] += d->M[f[a] * n + f[b]] * x[b];
      }
    }
    dgesv_(&nf, &one, A, &nf, ipiv, y, &nf, &info);
    double s = 0.0;
    for (int a = 0; a < nf; a++)
      s = fmax(s, fabs(y[a]));
    for (int a = 0; a < nf; a++)
      x[a] = y[a] / s;
  }
  if (info == 0) {
    double xkx = 0.0, xmx = 0.0;
    for (int a = 0; a < nf; a++)
      for (int b = 0; b < nf; b++) {
        xkx += x[a] * d->K[f[a] * n + f[b]] * x[b];
        xmx += x[a] * d->M[f[a] * n + f[b]] * x[b];
      }
    result = xkx / xmx;
  }
  free(f), free(ipiv), free(A), free(x), free(y);
  return result;
}

/* Eigenvalues of a symmetric n x n matrix A (copied), ascending; 0 or the LAPACK info. */
static inline int fe_dense_sym_eigenvalues(int n, const double *A, double *w) {
  int lwork = 8 * n + 64, info = 0;
  double *a = malloc(sizeof(double) * (size_t)n * (size_t)n),
         *work = malloc(sizeof(double) * (size_t)lwork);
  memcpy(a, A, sizeof(double) * (size_t)n * (size_t)n);
  dsyev_("N", "U", &n, a, &n, w, work, &lwork, &info);
  free(a), free(work);
  return info;
}
#endif
