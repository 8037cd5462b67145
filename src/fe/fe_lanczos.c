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
  fe_model *fm;
  int nt;           /* translational (massed) DOFs */
  int *tdof;        /* [nt] reduced DOF index */
  double *tsq;      /* [nt] sqrt(mass) */
  cholmod_dense *B; /* n_dof x block right-hand sides */
  int n_solves;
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
static fmb_status apply_op(lz_work *w, int ncol, const double *Y, double *Yout, double *Xout,
                           fmb_error *err) {
  fe_model *fm = w->fm;
  size_t nd = (size_t)fm->n_dof;
  cholmod_dense *B = cholmod_allocate_dense(nd, (size_t)ncol, nd, CHOLMOD_REAL, &fm->cc);
  if (!B)
    return fe_fail(err, FMB_ERR_NOMEM, "", "out of memory in the Lanczos solve");
  double *bx = B->x;
  memset(bx, 0, sizeof(double) * nd * (size_t)ncol);
  for (int c = 0; c < ncol; c++)
    for (int i = 0; i < w->nt; i++)
      bx[(size_t)c * nd + (size_t)w->tdof[i]] = w->tsq[i] * Y[(size_t)c * w->nt + i];
  cholmod_dense *X = cholmod_solve(CHOLMOD_A, fm->L, B, &fm->cc);
  cholmod_free_dense(&B, &fm->cc);
  if (!X)
    return fe_fail(err, FMB_ERR_NUMERIC, "", "CHOLMOD solve failed");
  w->n_solves += ncol;
  const double *xx = X->x;
  if (Yout)
    for (int c = 0; c < ncol; c++)
      for (int i = 0; i < w->nt; i++)
        Yout[(size_t)c * w->nt + i] = w->tsq[i] * xx[(size_t)c * nd + (size_t)w->tdof[i]];
  if (Xout)
    memcpy(Xout, xx, sizeof(double) * nd * (size_t)ncol);
  cholmod_free_dense(&X, &fm->cc);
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

fmb_status fe_lanczos(fe_model *fm, int n_modes, int block, int max_basis, double tol,
                      unsigned long seed, double *lambda, double *X, fe_lanczos_info *info,
                      fmb_error *err) {
  lz_work w;
  memset(&w, 0, sizeof w);
  w.fm = fm;
  int nd = fm->n_dof;
  for (int d = 0; d < nd; d++)
    if (fm->mdiag[d] > 0.0)
      w.nt++;
  if (n_modes > w.nt)
    return fe_fail(err, FMB_ERR_INPUT, "modes",
                   "%d modes requested but the mesh has only %d free translational DOFs", n_modes,
                   w.nt);
  int nt = w.nt, p = block;
  if (p > nt)
    p = nt;
  /* basis cap: a multiple of the block size, or every translational DOF */
  int kmax = max_basis > n_modes + p ? max_basis : n_modes + p;
  kmax += (p - kmax % p) % p;
  if (kmax > nt)
    kmax = nt;
  fmb_status st = FMB_OK;
  size_t ldh = (size_t)kmax + (size_t)p;
  w.tdof = malloc(sizeof(int) * (size_t)nt);
  w.tsq = malloc(sizeof(double) * (size_t)nt);
  double *V = malloc(sizeof(double) * (size_t)nt * ldh);
  double *H = calloc(ldh * ldh, sizeof(double));
  double *T = malloc(sizeof(double) * ldh * ldh);
  double *ev = malloc(sizeof(double) * ldh);
  double *Wb = malloc(sizeof(double) * (size_t)nt * (size_t)p);
  double *Yr = malloc(sizeof(double) * (size_t)nt * (size_t)n_modes);
  double *Rb = calloc((size_t)p * (size_t)p, sizeof(double));
  if (!w.tdof || !w.tsq || !V || !H || !T || !ev || !Wb || !Yr || !Rb) {
    st = fe_fail(err, FMB_ERR_NOMEM, "", "out of memory for a Lanczos basis of %d x %d", nt, kmax);
    goto done;
  }
  for (int d = 0, i = 0; d < nd; d++)
    if (fm->mdiag[d] > 0.0) {
      w.tdof[i] = d;
      w.tsq[i] = sqrt(fm->mdiag[d]);
      i++;
    }
  unsigned long long rs = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)seed;
  if (rs == 0)
    rs = 1;

  /* start block: C applied to a random block, so it already favours the wanted modes */
  for (size_t i = 0; i < (size_t)nt * (size_t)p; i++)
    Wb[i] = rng_uniform(&rs);
  if ((st = apply_op(&w, p, Wb, V, NULL, err)) != FMB_OK)
    goto done;
  int k = 0; /* basis columns accepted */
  int converged = 0, cur = 0;
  for (;;) {
    /* orthonormalize the newest block (in V[:, k:k+p]; for k = 0 the start block) */
    double *Vn = V + (size_t)k * nt;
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
      if (nrm > 1e-10 * before && nrm > 0.0) {
        Rb[c * p + c] = nrm;
      } else if (k + c < nt) {
        /* deflation: the block Krylov space lost a direction; continue with a fresh random
         * direction (its coupling coefficient is 0) */
        for (int i = 0; i < nt; i++)
          vc[i] = rng_uniform(&rs);
        for (int pass = 0; pass < 2; pass++) {
          orth_against(nt, k, V, 1, vc, NULL, 0, 0);
          for (int j = 0; j < c; j++) {
            double h = dot(nt, Vn + (size_t)j * nt, vc);
            for (int i = 0; i < nt; i++)
              vc[i] -= h * Vn[(size_t)j * nt + i];
          }
        }
        nrm = sqrt(dot(nt, vc, vc));
        Rb[c * p + c] = 0.0;
      }
      if (nrm > 0.0)
        for (int i = 0; i < nt; i++)
          vc[i] /= nrm;
    }
    if (k > 0) /* subdiagonal block of the previous block column */
      for (int c = 0; c < p; c++)
        for (int j = 0; j < p; j++)
          H[(size_t)(cur + c) * ldh + (size_t)(k + j)] = Rb[c * p + j];
    /* the residual norms of the Ritz pairs use Rb, the coupling to the block just built */
    if (k > 0) {
      /* Rayleigh-Ritz on the k-column basis */
      for (int c = 0; c < k; c++)
        for (int r = 0; r < k; r++)
          T[(size_t)c * k + r] =
              0.5 * (H[(size_t)c * ldh + (size_t)r] + H[(size_t)r * ldh + (size_t)c]);
      if (sym_eig(k, T, ev) != 0) {
        st = fe_fail(err, FMB_ERR_NUMERIC, "", "dsyev failed on the Lanczos projection");
        goto done;
      }
      converged = k >= n_modes; /* enough Ritz values to judge */
      for (int i = 0; i < n_modes && converged; i++) {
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
          converged = 0;
      }
      if (converged || k >= kmax || k + p > nt)
        break;
    }
    /* accept the new block and expand: W = C V_new */
    cur = k;
    k += p;
    double *Wn = V + (size_t)k * nt;
    if ((st = apply_op(&w, p, V + (size_t)cur * nt, Wn, NULL, err)) != FMB_OK)
      goto done;
    orth_against(nt, k, V, p, Wn, H, (int)ldh, cur);
  }
  if (k < n_modes) {
    st = fe_fail(err, FMB_ERR_INPUT, "modes",
                 "%d modes need a Lanczos basis of at least that size; the mesh gives %d "
                 "(refine it or ask for fewer modes)",
                 n_modes, k);
    goto done;
  }
  if (!converged && k < nt) {
    st = fe_fail(err, FMB_ERR_NUMERIC, "modes",
                 "block Lanczos did not converge to %g with a basis of %d vectors; raise "
                 "max_basis or loosen tol",
                 tol, k);
    goto done;
  }
  /* Ritz vectors y = V s for the n_modes largest theta, lifted to all DOFs */
  for (int i = 0; i < n_modes; i++) {
    int col = k - 1 - i;
    const double *s = T + (size_t)col * k;
    double *y = Yr + (size_t)i * nt;
    memset(y, 0, sizeof(double) * (size_t)nt);
    for (int j = 0; j < k; j++)
      for (int r = 0; r < nt; r++)
        y[r] += V[(size_t)j * nt + r] * s[j];
    for (int r = 0; r < nt; r++) /* x = A^-1 P^T S y / theta has the M-norm of y */
      y[r] /= ev[col];
  }
  if ((st = apply_op(&w, n_modes, Yr, NULL, X, err)) != FMB_OK)
    goto done;
  /* Rayleigh-Ritz with K and M on the lifted vectors: exact M-orthonormality */
  {
    int m = n_modes;
    double *KX = malloc(sizeof(double) * (size_t)nd * (size_t)m);
    double *Kp = malloc(sizeof(double) * (size_t)m * (size_t)m);
    double *Mp = malloc(sizeof(double) * (size_t)m * (size_t)m);
    double *Xn = malloc(sizeof(double) * (size_t)nd * (size_t)m);
    if (!KX || !Kp || !Mp || !Xn) {
      free(KX), free(Kp), free(Mp), free(Xn);
      st = fe_fail(err, FMB_ERR_NOMEM, "", "out of memory");
      goto done;
    }
    st = fe_model_kmult(fm, m, X, KX, err);
    for (int i = 0; i < m && st == FMB_OK; i++)
      for (int j = 0; j < m; j++) {
        double kij = 0.0, mij = 0.0;
        const double *xi = X + (size_t)i * nd, *xj = X + (size_t)j * nd;
        const double *kxj = KX + (size_t)j * nd;
        for (int d = 0; d < nd; d++) {
          kij += xi[d] * kxj[d];
          mij += xi[d] * fm->mdiag[d] * xj[d];
        }
        Kp[j * m + i] = kij;
        Mp[j * m + i] = mij;
      }
    for (int i = 0; i < m && st == FMB_OK; i++) /* symmetrize */
      for (int j = i + 1; j < m; j++) {
        Kp[j * m + i] = Kp[i * m + j] = 0.5 * (Kp[j * m + i] + Kp[i * m + j]);
        Mp[j * m + i] = Mp[i * m + j] = 0.5 * (Mp[j * m + i] + Mp[i * m + j]);
      }
    if (st == FMB_OK) {
      int itype = 1, lwork = -1, linfo = 0;
      double wq;
      dsygv_(&itype, "V", "U", &m, Kp, &m, Mp, &m, lambda, &wq, &lwork, &linfo);
      lwork = (int)wq;
      double *work = malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1));
      if (!work) {
        st = fe_fail(err, FMB_ERR_NOMEM, "", "out of memory");
      } else {
        dsygv_(&itype, "V", "U", &m, Kp, &m, Mp, &m, lambda, work, &lwork, &linfo);
        free(work);
        if (linfo != 0)
          st = fe_fail(err, FMB_ERR_NUMERIC, "", "dsygv failed (info %d) on the Ritz vectors",
                       linfo);
      }
    }
    if (st == FMB_OK) {
      memset(Xn, 0, sizeof(double) * (size_t)nd * (size_t)m);
      for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++) {
          double g = Kp[j * m + i];
          const double *xi = X + (size_t)i * nd;
          double *xo = Xn + (size_t)j * nd;
          for (int d = 0; d < nd; d++)
            xo[d] += g * xi[d];
        }
      memcpy(X, Xn, sizeof(double) * (size_t)nd * (size_t)m);
    }
    free(KX), free(Kp), free(Mp), free(Xn);
  }
  if (info) {
    info->basis_size = k;
    info->n_solves = w.n_solves;
  }
done:
  free(w.tdof), free(w.tsq), free(V), free(H), free(T), free(ev), free(Wb), free(Yr), free(Rb);
  return st;
}
