/* Composite-body assembly of Z and z (a fast path for eq. 95-102, same equations).
 *
 * Z = sum_i G_i^T M_i G_i with G_{i,k} = X_ik U_k for B_k on the path to B_i, where X_ik
 * shifts a 6-velocity from the origin of B_k to that of B_i (the product of the Gamma of
 * eq. 47/71 along the path; modal rows of Gamma are zero). Grouping the sum by subtrees
 * (on a flexible parent Gamma also has modal columns Mc: they add the blocks
 * X^T C Mc and Mc^T C Mc to the parent's composite, Mc^T Fc to its force, and the parent's
 * modal columns seen through that child, W0, replace U0 in the pairing below):
 *   K_j  = M_j + [sum_{c child of j} X_cj^T K_c(0:6,0:6) X_cj in the 6x6 block]
 *   Z_jj = U_j^T K_j U_j,   Z_jk = (U_j^T K_j(:, 0:6)) X_jk U_k(0:6, :)  for B_k < B_j
 *   z_j  = U_j^T Fc_j,      Fc_j = f*_j + [sum_c X_cj^T Fc_c(0:6)],  f*_j = f_j - M_j g^_j
 *
 * Two facts keep this cheap. (1) The 6x6 block of every M_i (rigid, eq. 86, or flexible,
 * eq. 89) and of every composite has the form [[m E, -h~], [h~, J]]: mass m, first moment h
 * and inertia J about the frame origin; a shift of the origin by r is
 *   h' = h + m r,   J' = J + m(|r|^2 E - r r^T) + 2 (r.h) E - r h^T - h r^T.
 * (2) Z_jk = F . U_k is a power, the same at any reference point, so the row block
 * F = U_j^T K_j(:, 0:6) and the columns U_k(0:6, :) are both moved once to the inertial
 * origin (f_w += r x f_v, u_v -= u_w x r) and then paired directly. Z costs
 * O(sum over bodies of depth) dot products of length 6; z costs O(n). */
#include <string.h>

#include "engine/stages.h"
#include "util/vec3.h"

typedef struct {
  double m, h[3], J[9];
} inertia6;

/* the 6x6 block of a dense body mass matrix (row stride dim) */
static void inertia_of(const double *M, int dim, inertia6 *I) {
  I->m = M[0];
  /* M_vw = -h~ = [[0, h2, -h1], [-h2, 0, h0], [h1, -h0, 0]] */
  I->h[0] = M[1 * dim + 5];
  I->h[1] = M[2 * dim + 3];
  I->h[2] = M[0 * dim + 4];
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      I->J[3 * r + c] = M[(3 + r) * dim + 3 + c];
}

/* P += child shifted to the parent's origin; r = child origin - parent origin */
static void add_shifted(inertia6 *P, const inertia6 *C, const double *r) {
  double rr = v3_dot(r, r), rh = v3_dot(r, C->h);
  for (int a = 0; a < 3; a++) {
    P->h[a] += C->h[a] + C->m * r[a];
    for (int b = 0; b < 3; b++)
      P->J[3 * a + b] += C->J[3 * a + b] - C->m * r[a] * r[b] - r[a] * C->h[b] - C->h[a] * r[b] +
                         (a == b ? C->m * rr + 2.0 * rh : 0.0);
  }
  P->m += C->m;
}

/* y = [[m E, -h~], [h~, J]] x for a 6-vector x */
static inline void inertia_mul(const inertia6 *I, const double *x, double *y) {
  double hw[3], hv[3], Jw[3];
  v3_cross(hw, I->h, x + 3);
  v3_cross(hv, I->h, x);
  m3_mulv(Jw, I->J, x + 3);
  for (int a = 0; a < 3; a++) {
    y[a] = I->m * x[a] - hw[a];
    y[3 + a] = hv[a] + Jw[a];
  }
}

/* Z_row,c = f . (motion column c at the origin) for every coordinate c of the hinges on the
 * path to B_j (f: a force row of body j at the origin). Through a hinge on a flexible parent
 * the parent's columns are those seen through that hinge (W0), otherwise U0. */
static void pair_with_ancestors(const fmb_model *m, fmb_data *d, int j, const int *cols, int nanc,
                                const double *f, int row) {
  int ny = m->ny;
  double *Zrow = d->Z + (size_t)row * ny;
  if (m->mcsize == 0) { /* no flexible parents: one flat list of ancestor coordinates */
    for (int q = 0; q < nanc; q++) {
      int c = cols[q];
      const double *u = d->U0 + 6 * c;
      double z = f[0] * u[0] + f[1] * u[1] + f[2] * u[2] + f[3] * u[3] + f[4] * u[4] + f[5] * u[5];
      Zrow[c] = z;
      d->Z[(size_t)c * ny + row] = z;
    }
    return;
  }
  for (int a = j; m->hinge[a].parent >= 0; a = m->hinge[a].parent) {
    const fmbi_hinge *hk = &m->hinge[m->hinge[a].parent];
    const double *w = m->hinge[a].ps ? d->W0 + m->hinge[a].woff : d->U0 + 6 * hk->yoff;
    for (int q = 0; q < hk->ny; q++) {
      const double *u = w + 6 * q;
      double z = f[0] * u[0] + f[1] * u[1] + f[2] * u[2] + f[3] * u[3] + f[4] * u[4] + f[5] * u[5];
      Zrow[hk->yoff + q] = z;
      d->Z[(size_t)(hk->yoff + q) * ny + row] = z;
    }
  }
}

/* g^_j = Gamma_ij g^_i + beta_ij (eq. 80); g^_0 = beta_0 at a root */
static void ghat_of(const fmb_model *m, fmb_data *d, int j) {
  const fmbi_body *b = &m->body[j];
  int dim = b->dim, p = m->hinge[j].parent;
  double *g = d->ghat + b->voff;
  const double *beta = d->beta + b->voff;
  if (p < 0) {
    memcpy(g, beta, sizeof(double) * (size_t)dim);
    return;
  }
  const double *gp = d->ghat + m->body[p].voff, *r = d->rij + 3 * j;
  double rxw[3];
  v3_cross(rxw, r, gp + 3);
  for (int q = 0; q < 3; q++) {
    g[q] = gp[q] - rxw[q] + beta[q];
    g[3 + q] = gp[3 + q] + beta[3 + q];
  }
  const fmbi_hinge *hj = &m->hinge[j];
  for (int q = 0; q < hj->ps; q++) /* Gamma's modal columns on a flexible parent */
    for (int r = 0; r < 6; r++)
      g[r] += d->mcol[hj->mcoff + r * hj->ps + q] * gp[6 + q];
  for (int q = 6; q < dim; q++)
    g[q] = beta[q];
}

/* K_j = M_j and Fc_j = f*_j = f_j - M_j g^_j (eq. 102) before the children are added: the
 * 6x6 block as an inertia6, the rest of a flexible M_j copied to Kd */
static void composite_of_body(const fmb_model *m, fmb_data *d, int j, inertia6 *Cj) {
  const fmbi_body *b = &m->body[j];
  int dim = b->dim;
  const double *M = d->M + m->moff[j], *g = d->ghat + b->voff;
  double *fc = d->Fc + b->voff;
  inertia_of(M, dim, Cj);
  if (dim > 6)
    memcpy(d->Kd + m->moff[j], M, sizeof(double) * (size_t)dim * (size_t)dim);
  if (dim == 6) {
    double Mg[6];
    inertia_mul(Cj, g, Mg);
    for (int r = 0; r < 6; r++)
      fc[r] = d->f[b->voff + r] - Mg[r];
  } else {
    for (int r = 0; r < dim; r++) {
      double acc = d->f[b->voff + r];
      for (int k = 0; k < dim; k++)
        acc -= M[r * dim + k] * g[k];
      fc[r] = acc;
    }
  }
}

/* Gamma = [X(r), mc] on a flexible parent: the modal blocks of the parent's composite and
 * force, Kd_p(0:6, 6+q) += X^T C mc_q, Kd_p(6+q, 6+q') += mc_q . C mc_q',
 * Fc_p(6+q) += mc_q . Fc_j(0:6) */
static void add_modal_blocks(const fmb_model *m, fmb_data *d, int j, const inertia6 *Cj) {
  const fmbi_hinge *hj = &m->hinge[j];
  int p = hj->parent, ps = hj->ps, dp = m->body[p].dim;
  const double *r = d->rij + 3 * j, *fc = d->Fc + m->body[j].voff, *mc = d->mcol + hj->mcoff;
  double *fp = d->Fc + m->body[p].voff;
  double *Kp = d->Kd + m->moff[p], t[6 * FMB_MAX_ATTACH_MODES];
  for (int q = 0; q < ps; q++) {
    double mq[6], tq[6], rxt[3];
    for (int k = 0; k < 6; k++)
      mq[k] = mc[k * ps + q];
    inertia_mul(Cj, mq, tq);
    memcpy(t + 6 * q, tq, sizeof tq);
    v3_cross(rxt, r, tq);
    for (int k = 0; k < 3; k++) {
      Kp[k * dp + 6 + q] += tq[k];
      Kp[(3 + k) * dp + 6 + q] += tq[3 + k] + rxt[k];
      Kp[(6 + q) * dp + k] += tq[k];
      Kp[(6 + q) * dp + 3 + k] += tq[3 + k] + rxt[k];
    }
    double fq = 0;
    for (int k = 0; k < 6; k++)
      fq += mq[k] * fc[k];
    fp[6 + q] += fq;
  }
  for (int q = 0; q < ps; q++)
    for (int q2 = 0; q2 < ps; q2++) {
      double acc = 0;
      for (int k = 0; k < 6; k++)
        acc += mc[k * ps + q] * t[6 * q2 + k];
      Kp[(6 + q) * dp + 6 + q2] += acc;
    }
}

/* K_p += X_jp^T K_j X_jp, Fc_p += X_jp^T Fc_j: body j's composite into its parent's */
static void add_child_to_parent(const fmb_model *m, fmb_data *d, int j, inertia6 *C) {
  int p = m->hinge[j].parent;
  const double *r = d->rij + 3 * j;
  const double *fc = d->Fc + m->body[j].voff;
  double *fp = d->Fc + m->body[p].voff, rxf[3];
  if (m->hinge[j].ps > 0)
    add_modal_blocks(m, d, j, &C[j]);
  add_shifted(&C[p], &C[j], r);
  v3_cross(rxf, r, fc);
  for (int q = 0; q < 3; q++) {
    fp[q] += fc[q];
    fp[3 + q] += fc[3 + q] + rxf[q];
  }
}

/* motion columns of every hinge at the inertial origin: u_v - u_w x r_k */
static void motion_columns_at_origin(const fmb_model *m, fmb_data *d) {
  double *U0 = d->U0;
  for (int k = 0; k < m->n; k++) {
    int nyk = m->hinge[k].ny;
    const double *U = d->U + m->uoff[k], *rk = d->r + 3 * k;
    double *u0 = U0 + 6 * m->hinge[k].yoff; /* column-major: 6 per coordinate */
    for (int c = 0; c < nyk; c++) {
      double uv[3] = {U[c], U[nyk + c], U[2 * nyk + c]};
      double uw[3] = {U[3 * nyk + c], U[4 * nyk + c], U[5 * nyk + c]}, wxr[3];
      v3_cross(wxr, uw, rk);
      for (int q = 0; q < 3; q++) {
        u0[6 * c + q] = uv[q] - wxr[q];
        u0[6 * c + 3 + q] = uw[q];
      }
    }
  }
}

/* through a hinge c on a flexible parent p, p's modal columns also move c by Gamma's modal
 * columns: W0_c = U0_p + [0 | mc shifted to the origin] */
static void parent_columns_through_hinges(const fmb_model *m, fmb_data *d) {
  for (int c = 0; c < m->n; c++) {
    const fmbi_hinge *hc = &m->hinge[c];
    if (hc->ps == 0)
      continue;
    const fmbi_hinge *hp = &m->hinge[hc->parent];
    double *w0 = d->W0 + hc->woff;
    const double *mc = d->mcol + hc->mcoff, *rc = d->r + 3 * c;
    memcpy(w0, d->U0 + 6 * hp->yoff, sizeof(double) * 6 * (size_t)hp->ny);
    for (int q = 0; q < hc->ps; q++) {
      double mv[3] = {mc[q], mc[hc->ps + q], mc[2 * hc->ps + q]};
      double mw[3] = {mc[3 * hc->ps + q], mc[4 * hc->ps + q], mc[5 * hc->ps + q]}, wxr[3];
      v3_cross(wxr, mw, rc);
      double *col = w0 + 6 * (hp->nq + q);
      for (int k = 0; k < 3; k++) {
        col[k] += mv[k] - wxr[k];
        col[3 + k] += mw[k];
      }
    }
  }
}

/* Z_jj = u^T K_j u, z_j = u^T Fc_j and Z_jk for the common case, a rigid body on a revolute
 * hinge: u is a single 6-vector */
static void rows_of_revolute_rigid(const fmb_model *m, fmb_data *d, int j, const inertia6 *Cj) {
  int ny = m->ny, y0 = m->hinge[j].yoff;
  const double *U = d->U + m->uoff[j], *fc = d->Fc + m->body[j].voff, *rj = d->r + 3 * j;
  double u[6] = {U[0], U[1], U[2], U[3], U[4], U[5]}, f[6], rxf[3];
  inertia_mul(Cj, u, f);
  double zjj = 0, zj = 0;
  for (int q = 0; q < 6; q++)
    zjj += u[q] * f[q], zj += u[q] * fc[q];
  d->Z[(size_t)y0 * ny + y0] = zjj;
  d->zbar[y0] = zj;
  v3_cross(rxf, rj, f);
  v3_add(f + 3, f + 3, rxf);
  pair_with_ancestors(m, d, j, m->cols + m->col_off[j], m->ncol[j] - 1, f, y0);
}

/* KU = K_j U_j (dim x nyj, in d->H) for a hinge with several coordinates */
static void composite_times_u(const fmb_model *m, fmb_data *d, int j, const inertia6 *Cj,
                              double *KU) {
  int dim = m->body[j].dim, nyj = m->hinge[j].ny;
  const double *U = d->U + m->uoff[j];
  if (dim == 6) {
    for (int c = 0; c < nyj; c++) {
      double u[6] = {U[c],           U[nyj + c],     U[2 * nyj + c],
                     U[3 * nyj + c], U[4 * nyj + c], U[5 * nyj + c]},
             y[6];
      inertia_mul(Cj, u, y);
      for (int r = 0; r < 6; r++)
        KU[r * nyj + c] = y[r];
    }
    return;
  }
  /* flexible: the composite replaces the 6x6 block of M_j; Kd holds the other blocks */
  const double *M = d->Kd + m->moff[j];
  for (int c = 0; c < nyj; c++) {
    double u[6], y[6];
    for (int q = 0; q < 6; q++)
      u[q] = U[q * nyj + c];
    inertia_mul(Cj, u, y);
    for (int r = 0; r < dim; r++) {
      double acc = r < 6 ? y[r] : 0.0;
      for (int k = r < 6 ? 6 : 0; k < dim; k++)
        acc += M[r * dim + k] * U[k * nyj + c];
      KU[r * nyj + c] = acc;
    }
  }
}

/* Z_jj = U_j^T K_j U_j, z_j = U_j^T Fc_j, and Z_jk = F . U_k for the ancestors, F the rows of
 * (K U)(0:6, :)^T, for a hinge with several coordinates */
static void rows_of_general(const fmb_model *m, fmb_data *d, int j, const inertia6 *Cj) {
  const fmbi_hinge *h = &m->hinge[j];
  int ny = m->ny, dim = m->body[j].dim, nyj = h->ny, y0 = h->yoff;
  const double *U = d->U + m->uoff[j], *fc = d->Fc + m->body[j].voff, *rj = d->r + 3 * j;
  const int *cols = m->cols + m->col_off[j];
  int nanc = m->ncol[j] - nyj;
  double *KU = d->H; /* dim x nyj */
  composite_times_u(m, d, j, Cj, KU);
  for (int a = 0; a < nyj; a++) {
    double za = 0;
    for (int r = 0; r < dim; r++)
      za += U[r * nyj + a] * fc[r];
    d->zbar[y0 + a] = za;
    for (int c = a; c < nyj; c++) {
      double acc = 0;
      for (int r = 0; r < dim; r++)
        acc += U[r * nyj + a] * KU[r * nyj + c];
      d->Z[(y0 + a) * ny + y0 + c] = d->Z[(y0 + c) * ny + y0 + a] = acc;
    }
  }
  /* rows of F = (K U)(0:6, :)^T moved to the inertial origin, paired with every ancestor */
  for (int a = 0; a < nyj; a++) {
    double f[6] = {KU[a],           KU[nyj + a],     KU[2 * nyj + a],
                   KU[3 * nyj + a], KU[4 * nyj + a], KU[5 * nyj + a]},
           rxf[3];
    v3_cross(rxf, rj, f);
    v3_add(f + 3, f + 3, rxf);
    pair_with_ancestors(m, d, j, cols, nanc, f, y0 + a);
  }
}

/* Z and z̄ (eq. 95-102, 104): composites from the leaves inwards, then the rows of Z per hinge */
void fmbi_stage_assemble_composite(const fmb_model *m, fmb_data *d) {
  int ny = m->ny, n = m->n;
  inertia6 *C = (inertia6 *)d->Kc; /* n composites (Kc holds msize >= 13 n doubles) */
  /* g^_j (eq. 80), f*_j = f_j - M_j g^_j (eq. 102), Fc_j = f*_j, K_j = M_j */
  for (int j = 0; j < n; j++) {
    ghat_of(m, d, j);
    composite_of_body(m, d, j, &C[j]);
  }
  /* children into parents, leaves first */
  for (int j = n - 1; j >= 0; j--)
    if (m->hinge[j].parent >= 0)
      add_child_to_parent(m, d, j, C);
  motion_columns_at_origin(m, d);
  parent_columns_through_hinges(m, d);
  /* pairs that share no path stay zero (eq. 100) */
  memset(d->Z, 0, sizeof(double) * (size_t)ny * (size_t)ny);
  for (int j = 0; j < n; j++) {
    if (m->body[j].dim == 6 && m->hinge[j].ny == 1)
      rows_of_revolute_rigid(m, d, j, &C[j]);
    else
      rows_of_general(m, d, j, &C[j]);
  }
  /* z̄ = z + f_ey (eq. 104, 85) */
  for (int j = 0; j < n; j++)
    if (fmbi_hinge_one_dof(&m->hinge[j]))
      d->zbar[m->hinge[j].yoff] += d->fey[m->hinge[j].yoff];
}
