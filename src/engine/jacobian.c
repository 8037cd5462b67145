/* Point and body Jacobians (MuJoCo's mj_jac) from the partial velocities of the recursive
 * kinematics: V_j = G_j ẏ on the ancestor columns c_j of body j (eq. 79), built parents
 * first as G_j = [Gamma_ij G_i, U_ij] exactly as the Jourdain assembly builds it (jourdain.c),
 * but only along the path B0 -> B_j. V_j = [v; omega; ȧ_j] is the velocity of the frame's
 * origin and the angular velocity, inertial components (eq. 16, 20), so for a point P fixed
 * in the frame at s (frame components), p = A_0j s,
 *   v_P = v + omega x p = G_v ẏ - p~ G_w ẏ,   omega = G_w ẏ.
 * The centroid of a flexible body moves with its modes, c(a) = (S0 + Psi a) / m (frame
 * components), so its velocity gains A_0j Psi ȧ_j / m on the body's own modal rates. */
#include <string.h>

#include "engine/stages.h"
#include "util/errors.h"
#include "util/vec3.h"

/* Common checks and the kinematics at the data's state. */
static fmb_status jac_begin(const fmb_model *m, fmb_data *d, int body, const char *fn,
                            fmb_error *err) {
  fmb_status st = fmbi_data_check_model(m, d, fn, err);
  if (st != FMB_OK)
    return st;
  if (body < 0 || body >= m->n)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, fn,
                      "body index %d out of range: the model has bodies 0..%d", body, m->n - 1);
  if (d->cb_state) /* from a callback of d: the kinematics of the state it is given */
    return FMB_OK;
  const double *y = d->state, *yd = d->state + m->nq;
  return fmbi_stage_kinematics(m, d, y, yd, d->t, err);
}

/* G_j (dim_j x ncol_j at d->G + goff[j]) for body j and each of its ancestors, parents first. */
static void partial_velocities(const fmb_model *m, fmb_data *d, int body) {
  for (int j = 0; j <= body; j++) {
    if (j != body && !fmb_model_is_ancestor(m, j, body))
      continue;
    const fmbi_body *b = &m->body[j];
    const fmbi_hinge *h = &m->hinge[j];
    int dim = b->dim, nc = m->ncol[j], p = h->parent, npc = 0;
    double *Gj = d->G + m->goff[j];
    const double *Uj = d->U + m->uoff[j];
    if (p >= 0) {
      npc = m->ncol[p];
      fmbi_apply_gamma(d->rij + 3 * j, d->mcol + h->mcoff, h->ps, dim, d->G + m->goff[p], npc, npc,
                       Gj, nc);
    }
    for (int r = 0; r < dim; r++)
      for (int c = 0; c < h->ny; c++)
        Gj[r * nc + npc + c] = Uj[r * h->ny + c];
  }
}

/* jacp, jacr (3 x ny, either NULL) of the point p = A_0j s (inertial components, from the
 * frame's origin) of body j, after partial_velocities. */
static void scatter(const fmb_model *m, const fmb_data *d, int body, const double p[3],
                    double *jacp, double *jacr) {
  int ny = m->ny, nc = m->ncol[body];
  const double *G = d->G + m->goff[body];
  const int *cols = m->cols + m->col_off[body];
  if (jacp)
    memset(jacp, 0, sizeof(double) * 3 * (size_t)ny);
  if (jacr)
    memset(jacr, 0, sizeof(double) * 3 * (size_t)ny);
  for (int c = 0; c < nc; c++) {
    double gv[3] = {G[c], G[nc + c], G[2 * nc + c]};
    double gw[3] = {G[3 * nc + c], G[4 * nc + c], G[5 * nc + c]};
    double wxp[3];
    v3_cross(wxp, gw, p);
    for (int r = 0; r < 3; r++) {
      if (jacp)
        jacp[r * ny + cols[c]] = gv[r] + wxp[r];
      if (jacr)
        jacr[r * ny + cols[c]] = gw[r];
    }
  }
}

fmb_status fmb_jacobian_point(const fmb_model *m, fmb_data *d, int body, const double point[3],
                              double *jacp, double *jacr, fmb_error *err) {
  fmb_status st = jac_begin(m, d, body, "fmb_jacobian_point", err);
  if (st != FMB_OK)
    return st;
  partial_velocities(m, d, body);
  const double zero[3] = {0, 0, 0};
  double p[3];
  m3_mulv(p, d->A + 9 * body, point ? point : zero);
  scatter(m, d, body, p, jacp, jacr);
  return FMB_OK;
}

fmb_status fmb_jacobian_body(const fmb_model *m, fmb_data *d, int body, double *jacp, double *jacr,
                             fmb_error *err) {
  fmb_status st = jac_begin(m, d, body, "fmb_jacobian_body", err);
  if (st != FMB_OK)
    return st;
  partial_velocities(m, d, body);
  const double zero[3] = {0, 0, 0};
  scatter(m, d, body, zero, jacp, jacr);
  return FMB_OK;
}

/* Gt(a)_ei = (Kt_e a)_i of geometric stiffening, 0 without it */
static double stiffening_gt(const fmbi_body *b, int e, int i, const double *a) {
  if (!b->kg)
    return 0.0;
  int s = b->nmodes;
  const double *K = b->kg + (size_t)(FMB_KG_ACCEL + e) * s * s + (size_t)i * s;
  double g = 0;
  for (int k = 0; k < s; k++)
    g += K[k] * a[k];
  return g;
}

fmb_status fmb_jacobian_com(const fmb_model *m, fmb_data *d, int body, double *jacp, double *jacr,
                            fmb_error *err) {
  fmb_status st = jac_begin(m, d, body, "fmb_jacobian_com", err);
  if (st != FMB_OK)
    return st;
  partial_velocities(m, d, body);
  const fmbi_body *b = &m->body[body];
  const fmbi_hinge *h = &m->hinge[body];
  const double *A = d->A + 9 * body,
               *a = (d->cb_state ? d->cb_state : d->state) + h->qoff + h->npos;
  /* c(a) = (S0 + Psi a + dS(a)) / m in the frame, then p = A c; dS, the first moment of the
   * second-order displacement of geometric stiffening (body_geometric.c): dS_e = 1/2 a^T Kt_e a,
   * whose rate is Gt(a) ȧ with Gt(a)_ei = (Kt_e a)_i. Its modal columns: A (Psi + Gt(a)) / m. */
  int s = b->nmodes;
  double c[3], p[3];
  for (int r = 0; r < 3; r++) {
    c[r] = b->S0[r];
    for (int i = 0; i < s; i++)
      c[r] += (b->Psi[r * s + i] + 0.5 * stiffening_gt(b, r, i, a)) * a[i];
    c[r] = b->mass > 0 ? c[r] / b->mass : 0.0;
  }
  m3_mulv(p, A, c);
  scatter(m, d, body, p, jacp, jacr);
  for (int i = 0; jacp && b->mass > 0 && i < s; i++) {
    double col[3], ac[3];
    for (int r = 0; r < 3; r++)
      col[r] = b->Psi[r * s + i] + stiffening_gt(b, r, i, a);
    m3_mulv(ac, A, col);
    for (int r = 0; r < 3; r++)
      jacp[r * m->ny + h->yoff + h->nq + i] += ac[r] / b->mass;
  }
  return FMB_OK;
}
