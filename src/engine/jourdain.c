/* Assembly of the Jourdain-principle equations Z ÿ = z + f_ey (eq. 94-104).
 *
 * For each body j, parents first:
 *   g^_j = Gamma_ij g^_i + beta_ij           the sum over l of g_{j,l} (eq. 80, 102),
 *   G_j  = [Gamma_ij G_i, U_ij]              on the ancestor columns of j (eq. 79),
 *   f*_j = f_j - M_j g^_j                    (eq. 102),
 *   Z[c_j, c_j] += G_j^T M_j G_j,  z[c_j] += G_j^T f*_j        (eq. 98-101),
 * where c_j lists the coordinates of the hinges on the path B0 -> B_j (the parent's list
 * followed by y_j's own), so only the blocks of eq. 100 that are not zero are formed.
 * Gamma_ij = [[E, -r~_ij, Mc], [0, E, Mc_w], [0, 0, 0]] (eq. 47, 71) is applied in closed
 * form; the modal columns Mc exist only for hinges on flexible parents (hinges.c). */
#include <string.h>

#include "engine/stages.h"
#include "util/vec3.h"

void fmbi_apply_gamma(const double *rij, const double *mc, int ps, int dim_j, const double *x,
                      int ldx, int ncols, double *out, int ldo) {
  for (int c = 0; c < ncols; c++) {
    double v[3] = {x[c], x[ldx + c], x[2 * ldx + c]};
    double w[3] = {x[3 * ldx + c], x[4 * ldx + c], x[5 * ldx + c]};
    double rxw[3];
    v3_cross(rxw, rij, w);
    for (int r = 0; r < 3; r++) {
      out[r * ldo + c] = v[r] - rxw[r];
      out[(3 + r) * ldo + c] = w[r];
    }
    for (int q = 0; q < ps; q++) {
      double xq = x[(6 + q) * ldx + c];
      for (int r = 0; r < 6; r++)
        out[r * ldo + c] += mc[r * ps + q] * xq;
    }
    for (int r = 6; r < dim_j; r++)
      out[r * ldo + c] = 0.0;
  }
}

void fmbi_stage_assemble(const fmb_model *m, fmb_data *d) {
  int ny = m->ny;
  memset(d->Z, 0, sizeof(double) * (size_t)ny * (size_t)ny);
  memset(d->zbar, 0, sizeof(double) * (size_t)ny);
  for (int j = 0; j < m->n; j++) {
    const fmbi_body *b = &m->body[j];
    const fmbi_hinge *h = &m->hinge[j];
    int dim = b->dim, nc = m->ncol[j], p = h->parent;
    double *Gj = d->G + m->goff[j];
    double *gj = d->ghat + b->voff;
    const double *Uj = d->U + m->uoff[j];
    int npc = 0;
    if (p >= 0) {
      npc = m->ncol[p];
      const double *mc = d->mcol + h->mcoff;
      fmbi_apply_gamma(d->rij + 3 * j, mc, h->ps, dim, d->G + m->goff[p], npc, npc, Gj, nc);
      fmbi_apply_gamma(d->rij + 3 * j, mc, h->ps, dim, d->ghat + m->body[p].voff, 1, 1, gj, 1);
    } else {
      memset(gj, 0, sizeof(double) * (size_t)dim);
    }
    for (int r = 0; r < dim; r++) {
      gj[r] += d->beta[b->voff + r];
      for (int c = 0; c < h->ny; c++)
        Gj[r * nc + npc + c] = Uj[r * h->ny + c];
    }
    /* f* = f - M g^, H = M G */
    const double *Mj = d->M + m->moff[j];
    double *fs = d->fstar + b->voff;
    for (int r = 0; r < dim; r++) {
      double acc = d->f[b->voff + r];
      for (int k = 0; k < dim; k++)
        acc -= Mj[r * dim + k] * gj[k];
      fs[r] = acc;
      for (int c = 0; c < nc; c++) {
        double hc = 0;
        for (int k = 0; k < dim; k++)
          hc += Mj[r * dim + k] * Gj[k * nc + c];
        d->H[r * nc + c] = hc;
      }
    }
    /* Z[c, c] += G^T H (upper triangle, mirrored below), z[c] += G^T f* */
    const int *cols = m->cols + m->col_off[j];
    for (int a = 0; a < nc; a++) {
      double za = 0;
      for (int r = 0; r < dim; r++)
        za += Gj[r * nc + a] * fs[r];
      d->zbar[cols[a]] += za;
      for (int c = a; c < nc; c++) {
        double zac = 0;
        for (int r = 0; r < dim; r++)
          zac += Gj[r * nc + a] * d->H[r * nc + c];
        d->Z[cols[a] * ny + cols[c]] += zac;
      }
    }
  }
  /* cols are increasing along every list, so accumulated entries sit in the upper triangle */
  for (int a = 0; a < ny; a++)
    for (int c = a + 1; c < ny; c++)
      d->Z[c * ny + a] = d->Z[a * ny + c];
  /* z̄ = z + f_ey (eq. 104): hinge forces on the revolute and prismatic coordinates (eq. 85) */
  for (int j = 0; j < m->n; j++)
    if (fmbi_hinge_one_dof(&m->hinge[j]))
      d->zbar[m->hinge[j].yoff] += d->fey[m->hinge[j].yoff];
}
