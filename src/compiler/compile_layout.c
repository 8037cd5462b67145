/* Compiler stage 5, layout: the compiled hinges (re-parented to the owners of welded bodies),
 * the generalized coordinates y = [y_1; ...; y_n], y_j = [q_j; a_j] (eq. 23), the ancestor
 * columns and G layout (eq. 79), the coordinate tree and the workspace sizes. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compiler/compile_internal.h"
#include "util/vec3.h"

/* P, the smallest rotation taking e_z to the unit axis u (about e_z x u), the hinge frame's
 * orientation in the child frame (conventions §3): with v = e_z x u and c = u_z,
 * P = E + v~ + v~^2 / (1 + c) (Rodrigues); for u = -e_z the half turn about x. */
static void hinge_frame_rotation(const double u[3], double P[9]) {
  if (u[2] <= -1.0 + 1e-12) {
    const double H[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};
    memcpy(P, H, sizeof H);
    return;
  }
  double v[3] = {-u[1], u[0], 0.0}, k = 1.0 / (1.0 + u[2]);
  double V[9] = {0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0}, V2[9];
  m3_mul(V2, V, V);
  for (int q = 0; q < 9; q++)
    P[q] = (q % 4 == 0 ? 1.0 : 0.0) + V[q] + k * V2[q];
}

/* The joint properties of a hinge: its unit axis (zero in the spec: the child's z axis, the
 * paper's hinges; compile_validate.c judges the spec's), damping, limits, effort and velocity
 * limit. */
static void layout_hinge_axis(fmbi_hinge *h, const fmb_hinge_spec *hs) {
  double n = sqrt(v3_dot(hs->axis, hs->axis));
  if (n > 0)
    v3_set(h->axis, hs->axis[0] / n, hs->axis[1] / n, hs->axis[2] / n);
  else
    v3_set(h->axis, 0, 0, 1);
  h->axis_z = h->axis[0] == 0 && h->axis[1] == 0 && h->axis[2] == 1;
  hinge_frame_rotation(h->axis, h->P);
  h->damping = hs->damping;
  h->has_limits = hs->has_limits;
  h->lower = hs->lower;
  h->upper = hs->upper;
  h->effort = hs->effort;
  h->velocity = hs->velocity;
}

/* Hinge c of the compiled model: its parent frame is the owner's, D0' = R D0, p' = t + R p;
 * its coordinates start at *ny (eq. 23) and its child's velocity V_c at *nvel. */
static void layout_hinge(fmbi_compile *c, int j, int *ny, int *nq, int *nvel) {
  fmb_model *m = c->m;
  int i = c->order[j], hj = c->parent_h[i];
  const fmb_hinge_spec *hs = &c->spec->hinges[hj];
  fmbi_hinge *h = &m->hinge[j];
  snprintf(h->name, sizeof h->name, "%s", hs->name);
  h->type = hs->type;
  int ps = c->hpar[hj];
  h->parent = ps < 0 ? -1 : c->cidx[ps];
  if (ps >= 0 && c->owner[ps] != ps) {
    m3_mul(h->D0, c->oR + 9 * ps, hs->D0);
    m3_mulv(h->p, c->oR + 9 * ps, hs->p);
    v3_add(h->p, h->p, c->ot + 3 * ps);
  } else {
    memcpy(h->D0, hs->D0, sizeof h->D0);
    v3_copy(h->p, hs->p);
  }
  v3_copy(h->a, hs->a);
  layout_hinge_axis(h, hs);
  m3_mul(h->D0P, h->D0, h->P);
  /* a hinge on a flexible parent sits at one of its attachment points (compile_modal.c) */
  h->attach = c->attach[hj];
  h->ps = h->attach >= 0 ? m->body[h->parent].nmodes : 0;
  h->nq = fmbi_compile_hinge_nq(h->type);
  h->yoff = *ny;
  h->ny = h->nq + m->body[j].nmodes;
  *ny += h->ny;
  h->attitude = h->type == FMB_HINGE_FREE ? (int)hs->attitude : FMB_ATTITUDE_EULER;
  h->npos = h->nq + (h->attitude == FMB_ATTITUDE_QUATERNION);
  h->qoff = *nq;
  *nq += h->npos + m->body[j].nmodes;
  m->body[j].voff = *nvel;
  *nvel += m->body[j].dim;
}

/* Coordinate names in the order of y: each hinge's q names, then its child's modal names. */
static void layout_coord_names(fmbi_compile *c) {
  fmb_model *m = c->m;
  for (int j = 0; j < c->n; j++) {
    const fmb_hinge_spec *hs = &c->spec->hinges[c->parent_h[c->order[j]]];
    const fmbi_hinge *h = &m->hinge[j];
    for (int k = 0; k < h->nq; k++)
      snprintf(m->coord_name[h->yoff + k], FMB_NAME_MAX, "%s", hs->coord[k]);
    for (int k = 0; k < m->body[j].nmodes; k++)
      fmbi_compile_modal_coord_name(m->coord_name[h->yoff + h->nq + k], FMB_NAME_MAX,
                                    m->body[j].name, k);
  }
}

/* The suffix of a hinge's quaternion and omega names: "1" for H1, else the hinge's name. */
static const char *hinge_suffix(const char *name) {
  return name[0] == 'H' && name[1] >= '0' && name[1] <= '9' ? name + 1 : name;
}

/* The names of the state (its CSV columns) and the position index of every rate. */
static void layout_state_names(fmbi_compile *c) {
  static const char *const wxyz = "wxyz";
  fmb_model *m = c->m;
  char(*sn)[FMB_NAME_MAX] = m->state_name;
  for (int j = 0; j < m->n; j++) {
    const fmbi_hinge *h = &m->hinge[j];
    int quat = h->attitude == FMB_ATTITUDE_QUATERNION;
    const char *sfx = hinge_suffix(h->name);
    for (int k = 0; k < h->ny; k++) {
      int iq = k < 3 || !quat ? h->qoff + k : (k < 6 ? -1 : h->qoff + k + 1);
      m->qidx[h->yoff + k] = iq;
      if (iq >= 0)
        snprintf(sn[iq], FMB_NAME_MAX, "%s", m->coord_name[h->yoff + k]);
      if (quat && k >= 3 && k < 6)
        snprintf(sn[m->nq + h->yoff + k], FMB_NAME_MAX, "omega%.*s_%c", FMB_NAME_MAX - 9, sfx,
                 "xyz"[k - 3]);
      else
        snprintf(sn[m->nq + h->yoff + k], FMB_NAME_MAX, "d%.*s", FMB_NAME_MAX - 2,
                 m->coord_name[h->yoff + k]);
    }
    for (int k = 0; quat && k < 4; k++)
      snprintf(sn[h->qoff + 3 + k], FMB_NAME_MAX, "quat%.*s_%c", FMB_NAME_MAX - 8, sfx, wxyz[k]);
  }
  snprintf(sn[m->nq + m->ny], FMB_NAME_MAX, "work_input");
  snprintf(sn[m->nq + m->ny + 1], FMB_NAME_MAX, "work_damping");
}

/* Ancestor lists (eq. 79: B_k < B_j) and the G layout: the columns of body j are those of
 * every hinge from B0 to j, its parent's list followed by its own y_j. Their sizes grow as
 * n depth (a chain's n (n + 1) / 2 lists): counted in a size_t and refused, located, beyond
 * the int offsets that index them. */
static fmb_status layout_columns(fmbi_compile *c) {
  fmb_model *m = c->m;
  int n = m->n;
  size_t total_cols = 0, gsize = 0;
  for (int j = 0; j < n; j++) {
    int p = m->hinge[j].parent;
    m->ncol[j] = (p >= 0 ? m->ncol[p] : 0) + m->hinge[j].ny;
    total_cols += (size_t)m->ncol[j];
    gsize += (size_t)m->body[j].dim * (size_t)m->ncol[j];
  }
  if (total_cols > INT_MAX || gsize > INT_MAX)
    return fmbi_compile_fail(c, 0, c->spec->name,
                             "the model is too large: its %d bodies and %d coordinates need "
                             "%zu ancestor columns and a G workspace of %zu numbers (at most "
                             "%d each)",
                             n, m->ny, total_cols, gsize, INT_MAX);
  m->ncols_total = total_cols;
  fmb_status st = fmbi_compile_alloc(c, FMB_MODEL_COLUMNS);
  if (st)
    return st;
  int off = 0, goff = 0;
  for (int j = 0; j < n; j++) {
    int p = m->hinge[j].parent, k = 0;
    m->col_off[j] = off;
    if (p >= 0) {
      memcpy(m->cols + off, m->cols + m->col_off[p], sizeof(int) * (size_t)m->ncol[p]);
      k = m->ncol[p];
    }
    for (int q = 0; q < m->hinge[j].ny; q++)
      m->cols[off + k + q] = m->hinge[j].yoff + q;
    off += m->ncol[j];
    m->goff[j] = goff;
    goff += m->body[j].dim * m->ncol[j];
  }
  m->gsize = goff;
  return FMB_OK;
}

/* The coordinate tree: lambda[i] is the coordinate before i on the path from B0 (the previous
 * one of the same hinge, or the last of the parent hinge), and each coordinate's ancestors,
 * nearest first (the sparsity of Z that fmb_solve_tree uses). */
static fmb_status layout_coord_tree(fmbi_compile *c) {
  fmb_model *m = c->m;
  int ny = m->ny;
  for (int j = 0; j < m->n; j++) {
    const fmbi_hinge *hc = &m->hinge[j];
    int p = hc->parent;
    for (int q = 0; q < hc->ny; q++)
      m->lambda[hc->yoff + q] =
          q > 0 ? hc->yoff + q - 1 : (p >= 0 ? m->hinge[p].yoff + m->hinge[p].ny - 1 : -1);
  }
  /* the lists' total size from the tree itself (ny (ny + 1) / 2 only for a chain): the depth
   * of k, 1 + its parent's (lambda[k] < k), held in anc_off until the lists are laid out */
  size_t total = 0;
  for (int k = 0; k < ny; k++) {
    m->anc_off[k] = m->lambda[k] < 0 ? 0 : m->anc_off[m->lambda[k]] + 1;
    total += (size_t)m->anc_off[k];
  }
  if (total > INT_MAX)
    return fmbi_compile_fail(c, 0, c->spec->name,
                             "the model is too large: its %d coordinates have %zu ancestors in "
                             "all (at most %d)",
                             ny, total, INT_MAX);
  m->nanc = total;
  fmb_status st = fmbi_compile_alloc(c, FMB_MODEL_ANC);
  if (st)
    return st;
  int off = 0;
  for (int k = 0; k < ny; k++) {
    m->anc_off[k] = off;
    for (int i = m->lambda[k]; i >= 0; i = m->lambda[i])
      m->anc[off++] = i;
  }
  m->anc_off[ny] = off;
  return FMB_OK;
}

/* Offsets and sizes of the per-body blocks of fmb_data (U_j, M_j, Gamma's modal columns, W0). */
static void layout_sizes(fmbi_compile *c) {
  fmb_model *m = c->m;
  m->mcsize = m->wsize = 0;
  for (int j = 0; j < m->n; j++) {
    fmbi_hinge *hc = &m->hinge[j];
    hc->mcoff = m->mcsize;
    hc->woff = m->wsize;
    if (hc->ps > 0) {
      m->mcsize += 6 * hc->ps;
      m->wsize += 6 * m->hinge[hc->parent].ny;
    }
  }
  m->usize = m->msize = m->smax = m->dmax = 0;
  for (int j = 0; j < m->n; j++) {
    const fmbi_body *b = &m->body[j];
    m->uoff[j] = m->usize;
    m->usize += b->dim * m->hinge[j].ny;
    m->moff[j] = m->msize;
    m->msize += b->dim * b->dim;
    if (b->nmodes > m->smax)
      m->smax = b->nmodes;
    if (b->dim > m->dmax)
      m->dmax = b->dim;
  }
}

/* D0 as a signed permutation when it is one (the common E, P1, P2): hinges.c then permutes
 * instead of multiplying. */
static void d0_permutation(fmbi_hinge *h) {
  h->d0_perm = 1;
  for (int col = 0; col < 3 && h->d0_perm; col++) {
    int nz = 0;
    for (int r = 0; r < 3; r++) {
      double v = h->D0[3 * r + col];
      if (v == 1.0 || v == -1.0) {
        h->d0_row[col] = r;
        h->d0_sign[col] = v;
        nz++;
      } else if (v != 0.0) {
        nz = 99;
      }
    }
    if (nz != 1)
      h->d0_perm = 0;
  }
}

/* The end-effector point in the frame of the compiled body that carries it. */
static void layout_end_effector(fmbi_compile *c) {
  const fmb_model_spec *spec = c->spec;
  fmb_model *m = c->m;
  m->has_ee = 0;
  if (!spec->has_end_effector)
    return;
  int eb = fmbi_compile_find_body(c, spec->ee_body);
  m->has_ee = 1;
  m->ee_body = c->cidx[eb];
  m3_mulv(m->ee_offset, c->oR + 9 * eb, spec->ee_offset);
  v3_add(m->ee_offset, m->ee_offset, c->ot + 3 * eb);
}

fmb_status fmbi_compile_layout(fmbi_compile *c) {
  fmb_model *m = c->m;
  fmb_status st = fmbi_compile_alloc(c, FMB_MODEL_HINGES);
  if (st)
    return st;
  int ny = 0, nq = 0, nvel = 0;
  for (int j = 0; j < c->n; j++)
    layout_hinge(c, j, &ny, &nq, &nvel);
  m->ny = ny;
  m->nq = nq;
  m->nquat = nq - ny;
  m->nvel = nvel;
  m->nstate = nq + ny + 2;
  if ((st = fmbi_compile_alloc(c, FMB_MODEL_COORDS)))
    return st;
  layout_coord_names(c);
  layout_state_names(c);
  if ((st = layout_columns(c)) || (st = layout_coord_tree(c)))
    return st;
  layout_sizes(c);
  layout_end_effector(c);
  for (int j = 0; j < c->n; j++)
    d0_permutation(&m->hinge[j]);
  m->omega_max = 0;
  for (int j = 0; j < c->n; j++)
    for (int k = 0; k < m->body[j].nmodes; k++)
      if (m->body[j].omega[k] > m->omega_max)
        m->omega_max = m->body[j].omega[k];
  return FMB_OK;
}
