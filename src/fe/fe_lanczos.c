/* Shift-invert block Lanczos for K x = lambda M x with a lumped M (docs/fe_modal.md §2).
 *
 * M is diagonal and nonzero only on translational DOFs (no rotary inertia). Writing
 * P for the selection of those DOFs and S = M_t^(1/2), the pencil is equivalent to the
 * symmetric positive definite problem
 *     C y = theta y,   C = S P (K - sigma M)^-1 P^T S,   theta = 1 / (lambda - sigma),
 * on the translational DOFs only (C is S times the inverse of K - sigma M condensed onto
 * them). Block Lanczos with full (twice classical Gram-Schmidt) reorthogonalization builds an
 * orthonormal basis V of a block Krylov space of C and the projection T = V^T C V; the
 * largest Ritz values theta are the eigenvalues nearest above the shift. Block size >= the
 * largest multiplicity (six rigid-body modes of a free plate) keeps repeated eigenvalues.
 * A Ritz vector is lifted back to all DOFs with one more solve, x = (K - sigma M)^-1 P^T S y
 * / theta (this restores the rotations that M does not see), and a final Rayleigh-Ritz step
 * with K and M on those vectors makes them M-orthonormal to rounding.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe_internal.h"

typedef struct lz_work {
  const fe_eig_op *op;
  int nt;     /* columns of S: the massed directions */
  int *sptr;  /* [nt + 1] column c of S holds the entries sptr[c] .. sptr[c + 1] - 1 */
  int *sdof;  /* [nnz(S)] reduced DOF index of each entry */
  double *sv; /* [nnz(S)] its value (diagonal M: one entry sqrt(m) per massed DOF) */
  int n_solves;
  int p;                 /* block size */
  size_t ldh;            /* leading dimension of H: basis cap + p */
  double *V;             /* [nt x ldh] the orthonormal basis, a block of p columns at a time */
  double *H;             /* [ldh x ldh] V^T C V, column-major */
  double *T;             /* [ldh^2] the projection's eigenvectors (k x k, column-major) */
  double *ev;            /* [ldh] its eigenvalues theta, ascending */
  double *Rb;            /* [p x p] R of the newest block's QR: R[j][c] = Rb[c*p+j] */
  unsigned long long rs; /* random state (start block, deflation) */
  cholmod_dense *B, *X, *Ys, *Es; /* the solve's right-hand sides, solution, workspace */
  double *G;                      /* [ldh x p] block CGS2 coefficients (op->blocked) */
  double **Z; /* [ldh / p] full-space images A^-1 P^T S V of the basis blocks (op->blocked) */
} lz_work;

static unsigned long long rng_next(unsigned long long *s) {
  /* xorshift64*: fixed seed, so the start block (and the result) is reproducible */
  unsigned long long x = *s;
  x ^= x >> 12;
  x ^= x << 25;
  x ^= x >> 27;
  *s = x;
  return x * 2685821657736338717ULL;
}

static double rng_uniform(unsigned long long *s) {
  return (double)(rng_next(s) >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/* Full-space solve: Xout[:, c] = A^-1 P^T S Y[:, c] for ncol columns; Xout is n_dof x ncol
 * (NULL: only return C Y in Yout, nt x ncol). */
/* b = S y (b zeroed first; a diagonal M assigns b_d = sqrt(m_d) y_i, its one term) */
static void s_apply(const lz_work *w, const double *y, double *b) {
  if (w->op->mdiag)
    for (int i = 0; i < w->nt; i++)
      b[w->sdof[i]] = w->sv[i] * y[i];
  else
    for (int i = 0; i < w->nt; i++)
      for (int q = w->sptr[i]; q < w->sptr[i + 1]; q++)
        b[w->sdof[q]] += w->sv[q] * y[i];
}

/* y = S^T x */
static void s_apply_t(const lz_work *w, const double *x, double *y) {
  for (int i = 0; i < w->nt; i++) {
    int q = w->sptr[i];
    double s = w->sv[q] * x[w->sdof[q]];
    for (q++; q < w->sptr[i + 1]; q++)
      s += w->sv[q] * x[w->sdof[q]];
    y[i] = s;
  }
}

/* The solve's dense blocks, kept across calls (cholmod_solve2 reuses X, Y, E when their
 * shape fits): no allocation, no page faults per block */
static fmb_status apply_op(lz_work *w, int ncol, const double *Y, double *Yout, double *Xout,
                           fmb_error *err) {
  const fe_eig_op *op = w->op;
  size_t nd = (size_t)op->n_dof;
  if (w->B && w->B->ncol != (size_t)ncol)
    cholmod_free_dense(&w->B, op->cc);
  if (!w->B)
    w->B = cholmod_allocate_dense(nd, (size_t)ncol, nd, CHOLMOD_REAL, op->cc);
  if (!w->B)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory in the Lanczos solve");
  double *bx = w->B->x;
  memset(bx, 0, sizeof(double) * nd * (size_t)ncol);
  for (int c = 0; c < ncol; c++)
    s_apply(w, Y + (size_t)c * w->nt, bx + (size_t)c * nd);
  if (!cholmod_solve2(CHOLMOD_A, op->L, w->B, NULL, &w->X, NULL, &w->Ys, &w->Es, op->cc))
    return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "", "CHOLMOD solve failed");
  w->n_solves += ncol;
  const double *xx = w->X->x;
  if (Yout)
    for (int c = 0; c < ncol; c++)
      s_apply_t(w, xx + (size_t)c * nd, Yout + (size_t)c * w->nt);
  if (Xout)
    memcpy(Xout, xx, sizeof(double) * nd * (size_t)ncol);
  return FMB_OK;
}

static double dot(int n, const double *a, const double *b) {
  double s = 0.0;
  for (int i = 0; i < n; i++)
    s += a[i] * b[i];
  return s;
}

/* Orthogonalize the ncol columns of W against the k columns of V twice (CGS2); the
 * coefficients are added to H[0:k, col0:col0+ncol] (H column-major, leading dim ldh). */
static void orth_against(int nt, int k, const double *V, int ncol, double *W, double *H, int ldh,
                         int col0) {
  for (int pass = 0; pass < 2; pass++)
    for (int c = 0; c < ncol; c++) {
      double *wc = W + (size_t)c * nt;
      for (int j = 0; j < k; j++) {
        double h = dot(nt, V + (size_t)j * nt, wc);
        if (H)
          H[(size_t)(col0 + c) * ldh + j] += h;
        const double *vj = V + (size_t)j * nt;
        for (int i = 0; i < nt; i++)
          wc[i] -= h * vj[i];
      }
    }
}

/* op->blocked: a dot product with four partial sums (independent adds: vectorized and not
 * bound by the latency of one chain of sums; rounding differs from dot's) */
static double dot4(int n, const double *a, const double *b) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i], s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2], s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; i++)
    s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

/* y[0:n] -= sum_j g[j] X[0:n, j] over nv columns of leading dimension ld, four columns per
 * sweep of y (a quarter of the memory traffic of one axpy per column) */
static void sub_columns(int n, int nv, const double *X, size_t ld, const double *g, double *y) {
  int j = 0;
  for (; j + 4 <= nv; j += 4) {
    const double *a0 = X + (size_t)j * ld, *a1 = a0 + ld, *a2 = a1 + ld, *a3 = a2 + ld;
    double g0 = g[j], g1 = g[j + 1], g2 = g[j + 2], g3 = g[j + 3];
    for (int i = 0; i < n; i++)
      y[i] -= (g0 * a0[i] + g1 * a1[i]) + (g2 * a2[i] + g3 * a3[i]);
  }
  for (; j < nv; j++) {
    const double *a = X + (size_t)j * ld;
    for (int i = 0; i < n; i++)
      y[i] -= g[j] * a[i];
  }
}

/* orth_against as block classical Gram-Schmidt twice (CGS2, "twice is enough"): per pass
 * G = V^T W, then W -= V G, each a single sweep of V; the coefficients added to H as there.
 * G: k x ncol work (column c at G + c k). */
static void orth_against_blocked(int nt, int k, const double *V, int ncol, double *W, double *H,
                                 int ldh, int col0, double *G) {
  for (int pass = 0; pass < 2; pass++) {
    for (int j = 0; j < k; j++)
      for (int c = 0; c < ncol; c++)
        G[(size_t)c * k + j] = dot4(nt, V + (size_t)j * nt, W + (size_t)c * nt);
    for (int c = 0; c < ncol; c++) {
      sub_columns(nt, k, V, (size_t)nt, G + (size_t)c * k, W + (size_t)c * nt);
      for (int j = 0; j < k; j++)
        H[(size_t)(col0 + c) * (size_t)ldh + (size_t)j] += G[(size_t)c * k + j];
    }
  }
}

/* Symmetric eigen-decomposition of the k x k matrix T (column-major, overwritten by the
 * eigenvectors), eigenvalues ascending into ev. */
static int sym_eig(int k, double *T, double *ev) {
  int lwork = -1, info = 0;
  double wq;
  dsyev_("V", "U", &k, T, &k, ev, &wq, &lwork, &info);
  lwork = (int)wq;
  double *work = malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1));
  if (!work)
    return -1;
  dsyev_("V", "U", &k, T, &k, ev, work, &lwork, &info);
  free(work);
  return info;
}

/* S with M = S S^T. Diagonal M: one column sqrt(m_d) e_d per massed DOF d. Dense blocks
 * M_b = Q diag(mu) Q^T (dsyev): the columns sqrt(mu_j) Q[:, j] for mu_j > 1e-12 max mu (the
 * block's null directions carry no mass). nt counts the columns; sptr, sdof, sv NULL: count
 * only. Returns nt, or -1 if dsyev failed. */
static int build_s(const fe_eig_op *op, int *sptr, int *sdof, double *sv) {
  int nt = 0, q = 0;
  if (op->mdiag) {
    for (int d = 0; d < op->n_dof; d++)
      if (op->mdiag[d] > 0.0) {
        if (sptr)
          sptr[nt] = q, sdof[q] = d, sv[q] = sqrt(op->mdiag[d]);
        nt++, q++;
      }
  } else
    for (int b = 0; b < op->n_mblk; b++) {
      int nb = op->mblk_ptr[b + 1] - op->mblk_ptr[b];
      const int *dofs = op->mblk_dof + op->mblk_ptr[b];
      double Q[36], mu[6], mmax = 0.0;
      memcpy(Q, op->mblk_val + 36 * (size_t)b, sizeof(double) * (size_t)nb * (size_t)nb);
      if (nb < 1 || nb > 6 || sym_eig(nb, Q, mu) != 0)
        return -1;
      for (int j = 0; j < nb; j++)
        mmax = mu[j] > mmax ? mu[j] : mmax;
      for (int j = 0; j < nb; j++)
        if (mu[j] > 1e-12 * mmax && mmax > 0.0) {
          if (sptr) {
            sptr[nt] = q;
            for (int r = 0; r < nb; r++)
              sdof[q + r] = dofs[r], sv[q + r] = sqrt(mu[j]) * Q[j * nb + r];
          }
          nt++, q += nb;
        }
    }
  if (sptr)
    sptr[nt] = q;
  return nt;
}

/* Column c of the newest block, vc (k + c < nt), lost its direction: continue with a fresh
 * random direction orthogonal to V[:, 0:k] and to the block's first c columns (twice); its
 * coupling coefficient is 0. Returns its norm. */
static double fresh_direction(lz_work *w, int k, int c, double *vc) {
  int nt = w->nt;
  const double *Vn = w->V + (size_t)k * nt;
  for (int i = 0; i < nt; i++)
    vc[i] = rng_uniform(&w->rs);
  for (int pass = 0; pass < 2; pass++) {
    orth_against(nt, k, w->V, 1, vc, NULL, 0, 0);
    for (int j = 0; j < c; j++) {
      double h = dot(nt, Vn + (size_t)j * nt, vc);
      for (int i = 0; i < nt; i++)
        vc[i] -= h * Vn[(size_t)j * nt + i];
    }
  }
  w->Rb[c * w->p + c] = 0.0;
  return sqrt(dot(nt, vc, vc));
}

/* QR of the newest block V[:, k:k+p] in place (for k = 0 the start block): CGS2 within the
 * block, R into Rb; a direction the block Krylov space lost is replaced (deflation) */
static void orthonormalize_block(lz_work *w, int k) {
  int nt = w->nt, p = w->p;
  double *Vn = w->V + (size_t)k * nt, *Rb = w->Rb;
  memset(Rb, 0, sizeof(double) * (size_t)p * (size_t)p);
  for (int c = 0; c < p; c++) {
    double *vc = Vn + (size_t)c * nt;
    double before = sqrt(dot(nt, vc, vc));
    for (int pass = 0; pass < 2; pass++)
      for (int j = 0; j < c; j++) {
        double h = dot(nt, Vn + (size_t)j * nt, vc);
        Rb[c * p + j] += h;
        for (int i = 0; i < nt; i++)
          vc[i] -= h * Vn[(size_t)j * nt + i];
      }
    double nrm = sqrt(dot(nt, vc, vc));
    if (nrm > 1e-10 * before && nrm > 0.0)
      Rb[c * p + c] = nrm;
    else if (k + c < nt)
      nrm = fresh_direction(w, k, c, vc);
    if (nrm > 0.0)
      for (int i = 0; i < nt; i++)
        vc[i] /= nrm;
  }
}

/* Rayleigh-Ritz on the k-column basis, T = (H + H^T)/2 = S diag(theta) S^T, and the test:
 * converged when the n_modes largest theta have || R s_last || <= tol |theta|. The residual
 * norms of the Ritz pairs use Rb, the coupling to the block just built (columns cur..). */
static fmb_status ritz_test(lz_work *w, int k, int cur, int n_modes, double tol, int *converged,
                            fmb_error *err) {
  int p = w->p;
  size_t ldh = w->ldh;
  const double *H = w->H, *Rb = w->Rb, *ev = w->ev;
  double *T = w->T;
  for (int c = 0; c < k; c++)
    for (int r = 0; r < k; r++)
      T[(size_t)c * k + r] =
          0.5 * (H[(size_t)c * ldh + (size_t)r] + H[(size_t)r * ldh + (size_t)c]);
  if (sym_eig(k, T, w->ev) != 0)
    return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "", "dsyev failed on the Lanczos projection");
  *converged = k >= n_modes; /* enough Ritz values to judge */
  for (int i = 0; i < n_modes && *converged; i++) {
    int col = k - 1 - i; /* largest theta first */
    const double *s = T + (size_t)col * k + cur;
    double res2 = 0.0;
    for (int j = 0; j < p; j++) { /* || R s_last || with R[j][c] = Rb[c*p+j] */
      double rj = 0.0;
      for (int c = j; c < p; c++)
        rj += Rb[c * p + j] * s[c];
      res2 += rj * rj;
    }
    if (!(sqrt(res2) <= tol * fabs(ev[col])))
      *converged = 0;
  }
  return FMB_OK;
}

/* Ritz vectors y = V s / theta for the n_modes largest theta, into Y (nt x n_modes): lifted by
 * x = A^-1 P^T S y they keep the M-norm of y */
static void ritz_vectors(const lz_work *w, int k, int n_modes, double *Y) {
  int nt = w->nt;
  for (int i = 0; i < n_modes; i++) {
    int col = k - 1 - i;
    const double *s = w->T + (size_t)col * k;
    double *y = Y + (size_t)i * nt;
    memset(y, 0, sizeof(double) * (size_t)nt);
    for (int j = 0; j < k; j++)
      for (int r = 0; r < nt; r++)
        y[r] += w->V[(size_t)j * nt + r] * s[j];
    for (int r = 0; r < nt; r++) /* x = A^-1 P^T S y / theta has the M-norm of y */
      y[r] /= w->ev[col];
  }
}

/* op->blocked: the lifted Ritz vectors without new solves, X = A^-1 P^T S V s / theta = Z s /
 * theta with the images Z of the k basis columns (X: n_dof x n_modes), by row chunks that
 * keep Z's rows in cache across the modes; -1: out of memory */
static int lift_images(const lz_work *w, int k, int n_modes, double *X) {
  int nd = w->op->n_dof, p = w->p;
  double *Sm = malloc(sizeof(double) * (size_t)k * (size_t)n_modes);
  if (!Sm)
    return -1;
  for (int i = 0; i < n_modes; i++) { /* negated: sub_columns subtracts */
    int col = k - 1 - i;
    for (int j = 0; j < k; j++)
      Sm[(size_t)i * k + j] = -w->T[(size_t)col * k + j] / w->ev[col];
  }
  memset(X, 0, sizeof(double) * (size_t)nd * (size_t)n_modes);
  for (int r0 = 0; r0 < nd; r0 += 1024) {
    int len = nd - r0 < 1024 ? nd - r0 : 1024;
    for (int i = 0; i < n_modes; i++)
      for (int b = 0; b < k / p; b++)
        sub_columns(len, p, w->Z[b] + r0, (size_t)nd, Sm + (size_t)i * k + (size_t)b * p,
                    X + (size_t)i * nd + r0);
  }
  free(Sm);
  return 0;
}

/* Kp = X^T K X and Mp = X^T M X (m x m, column-major, symmetrized), KX = K X given; SX =
 * S^T X (nt x m) for a block M (NULL for a diagonal one) */
static void project_km(const lz_work *w, int m, const double *X, const double *KX, const double *SX,
                       double *Kp, double *Mp) {
  const fe_eig_op *op = w->op;
  int nd = op->n_dof;
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++) {
      double kij = 0.0, mij = 0.0;
      const double *xi = X + (size_t)i * nd, *xj = X + (size_t)j * nd;
      const double *kxj = KX + (size_t)j * nd;
      if (op->blocked)
        kij = dot4(nd, xi, kxj);
      else
        for (int d = 0; d < nd; d++)
          kij += xi[d] * kxj[d];
      if (op->mdiag)
        for (int d = 0; d < nd; d++)
          mij += xi[d] * op->mdiag[d] * xj[d];
      else
        mij = (op->blocked ? dot4 : dot)(w->nt, SX + (size_t)i * w->nt, SX + (size_t)j * w->nt);
      Kp[j * m + i] = kij;
      Mp[j * m + i] = mij;
    }
  for (int i = 0; i < m; i++) /* symmetrize */
    for (int j = i + 1; j < m; j++) {
      Kp[j * m + i] = Kp[i * m + j] = 0.5 * (Kp[j * m + i] + Kp[i * m + j]);
      Mp[j * m + i] = Mp[i * m + j] = 0.5 * (Mp[j * m + i] + Mp[i * m + j]);
    }
}

/* Kp G = Mp G diag(lambda), G^T Mp G = E (LAPACK dsygv); G overwrites Kp */
static fmb_status solve_projected(int m, double *Kp, double *Mp, double *lambda, fmb_error *err) {
  int itype = 1, lwork = -1, linfo = 0;
  double wq;
  dsygv_(&itype, "V", "U", &m, Kp, &m, Mp, &m, lambda, &wq, &lwork, &linfo);
  lwork = (int)wq;
  double *work = malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1));
  if (!work)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
  dsygv_(&itype, "V", "U", &m, Kp, &m, Mp, &m, lambda, work, &lwork, &linfo);
  free(work);
  if (linfo != 0)
    return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "",
                      "dsygv failed (info %d) on the Ritz vectors", linfo);
  return FMB_OK;
}

/* Rayleigh-Ritz with K and M on the m lifted vectors X (n_dof x m): X <- X G with the
 * eigenvectors G of the projected pencil, exact M-orthonormality; lambda their eigenvalues */
static fmb_status km_rayleigh_ritz(const lz_work *w, int m, double *X, double *lambda,
                                   fmb_error *err) {
  const fe_eig_op *op = w->op;
  int nd = op->n_dof;
  double *KX = malloc(sizeof(double) * (size_t)nd * (size_t)m);
  double *Kp = malloc(sizeof(double) * (size_t)m * (size_t)m);
  double *Mp = malloc(sizeof(double) * (size_t)m * (size_t)m);
  double *Xn = malloc(sizeof(double) * (size_t)nd * (size_t)m);
  double *SX = op->mdiag ? NULL : malloc(sizeof(double) * (size_t)w->nt * (size_t)m);
  if (!KX || !Kp || !Mp || !Xn || (!op->mdiag && !SX)) {
    free(KX), free(Kp), free(Mp), free(Xn), free(SX);
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
  }
  fmb_status st = op->kmult(op->ctx, m, X, KX, err);
  if (st == FMB_OK) {
    if (SX)
      for (int j = 0; j < m; j++)
        s_apply_t(w, X + (size_t)j * nd, SX + (size_t)j * w->nt);
    project_km(w, m, X, KX, SX, Kp, Mp);
    st = solve_projected(m, Kp, Mp, lambda, err);
  }
  if (st == FMB_OK && op->blocked) {
    memset(Xn, 0, sizeof(double) * (size_t)nd * (size_t)m);
    for (int j = 0; j < m; j++) { /* X_new[:, j] = X G[:, j] by sub_columns of -G[:, j] */
      for (int i = 0; i < m; i++)
        Mp[i] = -Kp[j * m + i];
      sub_columns(nd, m, X, (size_t)nd, Mp, Xn + (size_t)j * nd);
    }
  } else if (st == FMB_OK) {
    memset(Xn, 0, sizeof(double) * (size_t)nd * (size_t)m);
    for (int j = 0; j < m; j++)
      for (int i = 0; i < m; i++) {
        double g = Kp[j * m + i];
        const double *xi = X + (size_t)i * nd;
        double *xo = Xn + (size_t)j * nd;
        for (int d = 0; d < nd; d++)
          xo[d] += g * xi[d];
      }
  }
  if (st == FMB_OK)
    memcpy(X, Xn, sizeof(double) * (size_t)nd * (size_t)m);
  free(KX), free(Kp), free(Mp), free(Xn), free(SX);
  return st;
}

/* Block Lanczos on C from a start block C W (W random): orthonormalize the newest block, store
 * its coupling as H's subdiagonal block, test the Ritz pairs, else expand by W = C V_new
 * orthogonalized against the basis (CGS2). *k: the basis size reached. */
static fmb_status lanczos_iterate(lz_work *w, int n_modes, int kmax, double tol, int *k_out,
                                  int *converged, fmb_error *err) {
  int nt = w->nt, p = w->p;
  size_t ldh = w->ldh, nd = (size_t)w->op->n_dof;
  double *V = w->V;
  int k = 0; /* basis columns accepted */
  int cur = 0;
  fmb_status st = FMB_OK;
  *converged = 0;
  for (;;) {
    orthonormalize_block(w, k);
    if (k > 0) /* subdiagonal block of the previous block column */
      for (int c = 0; c < p; c++)
        for (int j = 0; j < p; j++)
          w->H[(size_t)(cur + c) * ldh + (size_t)(k + j)] = w->Rb[c * p + j];
    if (k > 0) {
      if ((st = ritz_test(w, k, cur, n_modes, tol, converged, err)) != FMB_OK)
        break;
      if (*converged || k >= kmax || k + p > nt)
        break;
    }
    /* accept the new block and expand: W = C V_new */
    cur = k;
    k += p;
    double *Wn = V + (size_t)k * nt, *img = NULL;
    if (w->op->blocked && !(img = w->Z[cur / p] = malloc(sizeof(double) * nd * (size_t)p))) {
      st = fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory for the Lanczos images");
      break;
    }
    if ((st = apply_op(w, p, V + (size_t)cur * nt, Wn, img, err)) != FMB_OK)
      break;
    if (w->op->blocked)
      orth_against_blocked(nt, k, V, p, Wn, w->H, (int)ldh, cur, w->G);
    else
      orth_against(nt, k, V, p, Wn, w->H, (int)ldh, cur);
  }
  *k_out = k;
  return st;
}

/* basis cap: a multiple of the block size p, or every translational DOF */
static int basis_cap(int n_modes, int p, int nt, int max_basis) {
  int kmax = max_basis > n_modes + p ? max_basis : n_modes + p;
  kmax += (p - kmax % p) % p;
  if (kmax > nt)
    kmax = nt;
  return kmax;
}

/* The basis and its projection for w->nt, w->p, w->ldh; -1: out of memory (freed by the
 * caller) */
static int lz_alloc(lz_work *w) {
  size_t nt = (size_t)w->nt, ldh = w->ldh, p = (size_t)w->p;
  size_t ns = w->op->mdiag ? nt : 6 * nt;
  w->sptr = malloc(sizeof(int) * (nt + 1));
  w->sdof = malloc(sizeof(int) * ns);
  w->sv = malloc(sizeof(double) * ns);
  w->V = malloc(sizeof(double) * nt * ldh);
  w->H = calloc(ldh * ldh, sizeof(double));
  w->T = malloc(sizeof(double) * ldh * ldh);
  w->ev = malloc(sizeof(double) * ldh);
  w->Rb = calloc(p * p, sizeof(double));
  if (w->op->blocked) {
    w->G = malloc(sizeof(double) * ldh * p);
    w->Z = calloc(ldh / p + 1, sizeof(double *));
    if (!w->G || !w->Z)
      return -1;
  }
  return w->sptr && w->sdof && w->sv && w->V && w->H && w->T && w->ev && w->Rb ? 0 : -1;
}

/* The n_modes eigenpairs nearest above the shift: select P, S; start block; iterate; lift;
 * Rayleigh-Ritz with K and M */
fmb_status fe_lanczos_op(const fe_eig_op *op, int n_modes, int block, int max_basis, double tol,
                         unsigned long seed, double *lambda, double *X, fe_lanczos_info *info,
                         fmb_error *err) {
  lz_work w;
  memset(&w, 0, sizeof w);
  w.op = op;
  w.nt = build_s(op, NULL, NULL, NULL);
  if (w.nt < 0)
    return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "", "dsyev failed on a mass block");
  if (n_modes > w.nt)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "modes",
                      "%d modes requested but the mesh has only %d free translational DOFs",
                      n_modes, w.nt);
  int nt = w.nt, p = block;
  if (p > nt)
    p = nt;
  int kmax = basis_cap(n_modes, p, nt, max_basis);
  fmb_status st = FMB_OK;
  w.p = p;
  w.ldh = (size_t)kmax + (size_t)p;
  double *Wb = malloc(sizeof(double) * (size_t)nt * (size_t)p);
  double *Yr = malloc(sizeof(double) * (size_t)nt * (size_t)n_modes);
  int k = 0, converged = 0;
  if (lz_alloc(&w) != 0 || !Wb || !Yr) {
    st = fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory for a Lanczos basis of %d x %d",
                    nt, kmax);
    goto done;
  }
  build_s(op, w.sptr, w.sdof, w.sv);
  w.rs = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)seed;
  if (w.rs == 0)
    w.rs = 1;

  /* start block: C applied to a random block, so it already favours the wanted modes */
  for (size_t i = 0; i < (size_t)nt * (size_t)p; i++)
    Wb[i] = rng_uniform(&w.rs);
  if ((st = apply_op(&w, p, Wb, w.V, NULL, err)) != FMB_OK)
    goto done;
  if ((st = lanczos_iterate(&w, n_modes, kmax, tol, &k, &converged, err)) != FMB_OK)
    goto done;
  if (k < n_modes) {
    st = fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "modes",
                    "%d modes need a Lanczos basis of at least that size; the mesh gives %d "
                    "(refine it or ask for fewer modes)",
                    n_modes, k);
    goto done;
  }
  if (!converged && k < nt) {
    st = fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "modes",
                    "block Lanczos did not converge to %g with a basis of %d vectors; raise "
                    "max_basis or loosen tol",
                    tol, k);
    goto done;
  }
  /* Ritz vectors lifted to all DOFs, then Rayleigh-Ritz with K and M on them */
  if (op->blocked && lift_images(&w, k, n_modes, X) != 0) {
    st = fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
    goto done;
  }
  if (!op->blocked)
    ritz_vectors(&w, k, n_modes, Yr);
  if (!op->blocked && (st = apply_op(&w, n_modes, Yr, NULL, X, err)) != FMB_OK)
    goto done;
  if ((st = km_rayleigh_ritz(&w, n_modes, X, lambda, err)) != FMB_OK)
    goto done;
  if (info) {
    info->basis_size = k;
    info->n_solves = w.n_solves;
  }
done:
  free(w.sptr), free(w.sdof), free(w.sv), free(w.V), free(w.H), free(w.T), free(w.ev), free(Wb),
      free(Yr), free(w.Rb);
  cholmod_free_dense(&w.B, op->cc), cholmod_free_dense(&w.X, op->cc);
  cholmod_free_dense(&w.Ys, op->cc), cholmod_free_dense(&w.Es, op->cc);
  for (size_t b = 0; w.Z && b <= w.ldh / (size_t)w.p; b++)
    free(w.Z[b]);
  free(w.Z), free(w.G);
  return st;
}

void fe_pencil_op(fe_pencil *p, fe_eig_op *op) {
  memset(op, 0, sizeof *op);
  op->n_dof = p->n_dof;
  op->mdiag = p->mdiag;
  op->n_mblk = p->n_mblk;
  op->mblk_ptr = p->mblk_ptr, op->mblk_dof = p->mblk_dof, op->mblk_val = p->mblk_val;
  op->cc = &p->cc;
  op->L = p->L;
  op->kmult = fe_pencil_kmult;
  op->ctx = p;
}

fmb_status fe_lanczos(fe_model *fm, int n_modes, int block, int max_basis, double tol,
                      unsigned long seed, double *lambda, double *X, fe_lanczos_info *info,
                      fmb_error *err) {
  fe_eig_op op;
  fe_pencil_op(&fm->a.pen, &op);
  op.blocked = 0; /* lifted by a solve: the rotations, massless, to their residual floor */
  return fe_lanczos_op(&op, n_modes, block, max_basis, tol, seed, lambda, X, info, err);
}
