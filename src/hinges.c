/* Hinge kinematics (§3.3.4, §3.3.5): for hinge H_j between parent B_i and child B_j,
 * the orientation A_0j, the origin r_j, the velocity V_j = Gamma_ij V_i + U_ij ẏ_j
 * (eq. 46, 49, 70) and the velocity-product acceleration beta_ij (eq. 53, 54, 73).
 *
 * Gamma_ij always has the form [[E, -r~_ij, 0], [0, E, 0], [0, 0, 0]] (eq. 47, 71): the
 * parent is rigid at the hinge, so only r_ij is stored. */
#include <math.h>
#include <string.h>

#include "hinges.h"
#include "vec3.h"

void fmb_euler_xyz_to_matrix(const double e[3], double A[9]) {
  /* eq. 29 with the corrected Ry (spec §3): A = Rx(alpha) Ry(beta) Rz(gamma). */
  double ca = cos(e[0]), sa = sin(e[0]), cb = cos(e[1]), sb = sin(e[1]), cg = cos(e[2]),
         sg = sin(e[2]);
  A[0] = cb * cg;
  A[1] = -cb * sg;
  A[2] = sb;
  A[3] = ca * sg + sa * sb * cg;
  A[4] = ca * cg - sa * sb * sg;
  A[5] = -sa * cb;
  A[6] = sa * sg - ca * sb * cg;
  A[7] = sa * cg + ca * sb * sg;
  A[8] = ca * cb;
}

void fmb_matrix_to_euler_xyz(const double A[9], double e[3]) {
  double sb = A[2] > 1.0 ? 1.0 : (A[2] < -1.0 ? -1.0 : A[2]);
  e[1] = asin(sb);
  if (fabs(sb) < 1.0 - 1e-12) {
    e[0] = atan2(-A[5], A[8]);
    e[2] = atan2(-A[1], A[0]);
  } else { /* gimbal lock: put everything in alpha */
    e[2] = 0.0;
    e[0] = atan2(A[7], A[4]);
  }
}

/* Free hinge H1 (eq. 21, 29, 31-35, 49-51, 53): q = [r; alpha, beta, gamma].
 * V = [ṙ; N(Psi) dPsi; da], U = diag(E, N, E_s), beta = [0; dN dPsi; 0]. */
static int free_hinge(const fmb_hinge *h, int dim, const double *q, const double *qd,
                      double cos_min, fmb_hinge_kin *k) {
  const double *psi = q + 3, *dpsi = qd + 3;
  double ca = cos(psi[0]), sa = sin(psi[0]), cb = cos(psi[1]), sb = sin(psi[1]);
  if (fabs(cb) < cos_min)
    return -1;
  fmb_euler_xyz_to_matrix(psi, k->A);
  v3_copy(k->r, q);
  v3_set(k->rij, 0, 0, 0);
  /* eq. 18 */
  double N[9] = {1, 0, sb, 0, ca, -sa * cb, 0, sa, ca * cb};
  double da = dpsi[0], db = dpsi[1];
  double Nd[9] = {0, 0,        cb * db,
                  0, -sa * da, -ca * cb * da + sa * sb * db,
                  0, ca * da,  -sa * cb * da - ca * sb * db};
  int ny = h->ny;
  double *U = k->U;
  memset(U, 0, sizeof(double) * (size_t)dim * (size_t)ny);
  for (int r = 0; r < 3; r++) {
    U[r * ny + r] = 1.0;
    for (int c = 0; c < 3; c++)
      U[(3 + r) * ny + 3 + c] = N[3 * r + c];
  }
  for (int r = 6; r < dim; r++)
    U[r * ny + r] = 1.0;
  v3_copy(k->V, qd);
  m3_mulv(k->V + 3, N, dpsi);
  for (int r = 6; r < dim; r++)
    k->V[r] = qd[r];
  memset(k->beta, 0, sizeof(double) * (size_t)dim);
  m3_mulv(k->beta + 3, Nd, dpsi);
  return 0;
}

/* Revolute hinge, rigid-rigid (eq. 24-25, 30, 36-48, 52, 54) and rigid-flexible with a
 * root-clamped child (eq. 57-73 with phi_t = phi_r = 0):
 *   A_0j = A_0i D_j0 Rz(q_j),  h_j = A_0j e_z (child's z axis, spec §3),
 *   r_j = r_i + A_0i p_ij + A_0j a_j,  r_ij = A_0i p_ij + A_0j a_j,
 *   omega_j = omega_i + h_j dq_j,      v_j = v_i + omega_i x r_ij + (h_j x c_j) dq_j
 * with c_j = A_0j a_j = -s_jQ (eq. 44 with the tilde restored, spec §6). Differentiating,
 *   beta_v = w_i x (w_i x A_0i p) + w_j x (w_j x c_j) + dq (w_i x h_j) x c_j
 *   beta_w = dq w_i x h_j. */
static void revolute_hinge(const fmb_hinge *h, int dim, const double *Ai, const double *ri,
                           const double *Vi, const double *q, const double *qd, fmb_hinge_kin *k) {
  double Rz[9], AD[9];
  m3_rotz(Rz, cos(q[0]), sin(q[0]));
  m3_mul(AD, Ai, h->D0);
  m3_mul(k->A, AD, Rz);
  double hj[3] = {k->A[2], k->A[5], k->A[8]};
  double P[3], c[3];
  m3_mulv(P, Ai, h->p);
  m3_mulv(c, k->A, h->a);
  v3_add(k->rij, P, c);
  v3_add(k->r, ri, k->rij);
  const double *wi = Vi + 3;
  double dq = qd[0];
  double hxc[3];
  v3_cross(hxc, hj, c);
  int ny = h->ny;
  double *U = k->U;
  memset(U, 0, sizeof(double) * (size_t)dim * (size_t)ny);
  for (int r = 0; r < 3; r++) {
    U[r * ny] = hxc[r];
    U[(3 + r) * ny] = hj[r];
  }
  for (int r = 6; r < dim; r++)
    U[r * ny + (r - 5)] = 1.0;
  /* V_j = Gamma V_i + U ẏ_j */
  double t[3];
  v3_cross(t, wi, k->rij);
  for (int r = 0; r < 3; r++) {
    k->V[r] = Vi[r] + t[r] + hxc[r] * dq;
    k->V[3 + r] = wi[r] + hj[r] * dq;
  }
  for (int r = 6; r < dim; r++)
    k->V[r] = qd[r - 5];
  const double *wj = k->V + 3;
  double wP[3], wwP[3], wc[3], wwc[3], wh[3], whc[3];
  v3_cross(wP, wi, P);
  v3_cross(wwP, wi, wP);
  v3_cross(wc, wj, c);
  v3_cross(wwc, wj, wc);
  v3_cross(wh, wi, hj);
  v3_cross(whc, wh, c);
  memset(k->beta, 0, sizeof(double) * (size_t)dim);
  for (int r = 0; r < 3; r++) {
    k->beta[r] = wwP[r] + wwc[r] + dq * whc[r];
    k->beta[3 + r] = dq * wh[r];
  }
}

int fmb_hinge_kinematics(const fmb_hinge *h, int dim, const double *Ai, const double *ri,
                         const double *Vi, const double *y, const double *yd, double cos_min,
                         fmb_hinge_kin *k) {
  if (h->type == FMB_HINGE_FREE)
    return free_hinge(h, dim, y + h->yoff, yd + h->yoff, cos_min, k);
  revolute_hinge(h, dim, Ai, ri, Vi, y + h->yoff, yd + h->yoff, k);
  return 0;
}
