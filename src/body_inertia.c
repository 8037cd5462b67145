/* Generalized mass matrix M_i and quadratic-velocity vector w_i of one body
 * (rigid: eq. 86-88; flexible: eq. 89-91 with the exact lumped-mass kinetic energy of
 * spec §5), in the inertial frame, for V = [v; omega; da] where v is the velocity of the
 * body-frame origin.
 *
 * Derivation. Node k is at r + A s_k with s_k = s_k0 + Phi_k a (body frame), so its velocity
 * is  L_k V  with  L_k = [E, -(A s_k)~, A Phi_k]  and  M = sum m_k L_k^T L_k.  Its acceleration
 * is  L_k dV + c_k  with  c_k = w x (w x A s_k) + 2 w x (A Phi_k da),  and Jourdain's principle
 * (eq. 83) gives  w_i = sum m_k L_k^T c_k.  With the invariants of model_internal.h and
 *   S1 = S0 + Psi a,   Q_i = Q0_i + sum_j a_j C_ji,   D = D0 + sum_i a_i (Q0_i^T + Q_i)
 *   J = tr(D) E - D  (inertia about the origin),  x_i = sum m_k s_k x Phi_ki = ax(Q_i^T - Q_i)
 * the blocks are (wb = A^T w, P = sum_i da_i Q_i^T):
 *   M_vv = m E,  M_vw = -(A S1)~,  M_va = A Psi,  M_ww = A J A^T,  M_wa = A [x_1..x_s],
 *   M_aa = sum m_k Phi_k^T Phi_k
 *   w_v = w x (w x A S1) + 2 w x (A Psi da)
 *   w_w = w x (A J A^T w) + 2 A (tr(P) wb - P wb)
 *   w_a,i = wb^T Q_i wb - |wb|^2 tr(Q_i) + 2 sum_j da_j wb . ax(C_ij - C_ji)
 * For a rigid body (s = 0) with its frame at the centroid (S0 = 0) these are eq. 86 and 88.
 * Every sum over nodes is precomputed, so the cost is O(s^2), independent of the node count. */
#include <string.h>

#include "body_inertia.h"
#include "vec3.h"

void fmb_body_moments(const fmb_body *b, const double *a, fmb_body_moments_t *mo) {
  int s = b->nmodes;
  v3_copy(mo->S1, b->S0);
  memcpy(mo->D, b->D0, 9 * sizeof(double));
  for (int i = 0; i < s; i++) {
    double *Qi = mo->Q + 9 * i;
    memcpy(Qi, b->Q0 + 9 * i, 9 * sizeof(double));
    for (int j = 0; j < s; j++) {
      const double *Cji = b->C + 9 * ((size_t)j * s + i);
      for (int q = 0; q < 9; q++)
        Qi[q] += a[j] * Cji[q];
    }
    const double *Q0i = b->Q0 + 9 * i;
    for (int r = 0; r < 3; r++) {
      mo->S1[r] += b->Psi[r * s + i] * a[i];
      for (int c = 0; c < 3; c++)
        mo->D[3 * r + c] += a[i] * (Q0i[3 * c + r] + Qi[3 * r + c]);
    }
  }
  double tr = m3_trace(mo->D);
  for (int q = 0; q < 9; q++)
    mo->J[q] = (q % 4 == 0 ? tr : 0.0) - mo->D[q];
}

void fmb_body_mass_matrix(const fmb_body *b, const double *A, const fmb_body_moments_t *mo,
                          double *M) {
  int s = b->nmodes, n = b->dim;
  memset(M, 0, sizeof(double) * (size_t)n * (size_t)n);
  double AS1[3], AJ[9], AJAt[9];
  m3_mulv(AS1, A, mo->S1);
  m3_mul(AJ, A, mo->J);
  m3_mul_bt(AJAt, AJ, A);
  double x = AS1[0], y = AS1[1], z = AS1[2];
  double Sk[9] = {0, -z, y, z, 0, -x, -y, x, 0}; /* (A S1)~ */
  for (int r = 0; r < 3; r++) {
    M[r * n + r] = b->mass;
    for (int c = 0; c < 3; c++) {
      M[(3 + r) * n + 3 + c] = AJAt[3 * r + c];
      M[r * n + 3 + c] = -Sk[3 * r + c];
      M[(3 + r) * n + c] = Sk[3 * r + c];
    }
  }
  for (int i = 0; i < s; i++) {
    const double *Qi = mo->Q + 9 * i;
    double psi[3] = {b->Psi[i], b->Psi[s + i], b->Psi[2 * s + i]}, Apsi[3];
    /* x_i = sum m s x Phi_i = ax(Q_i^T - Q_i) */
    double xi[3] = {Qi[5] - Qi[7], Qi[6] - Qi[2], Qi[1] - Qi[3]}, Axi[3];
    m3_mulv(Apsi, A, psi);
    m3_mulv(Axi, A, xi);
    for (int r = 0; r < 3; r++) {
      M[r * n + 6 + i] = M[(6 + i) * n + r] = Apsi[r];
      M[(3 + r) * n + 6 + i] = M[(6 + i) * n + 3 + r] = Axi[r];
    }
    for (int j = 0; j < s; j++)
      M[(6 + i) * n + 6 + j] = b->Maa[i * s + j];
  }
}

void fmb_body_quadratic(const fmb_body *b, const double *A, const fmb_body_moments_t *mo,
                        const double *V, double *w) {
  int s = b->nmodes;
  const double *om = V + 3, *da = V + 6;
  double wb[3], Jw[3], wJw[3];
  m3_tmulv(wb, A, om);
  m3_mulv(Jw, mo->J, wb);
  v3_cross(wJw, wb, Jw);
  double u[3] = {0, 0, 0}; /* Psi da */
  double P[9] = {0};       /* sum_i da_i Q_i^T */
  double ww = v3_dot(wb, wb);
  for (int i = 0; i < s; i++) {
    const double *Qi = mo->Q + 9 * i;
    for (int r = 0; r < 3; r++) {
      u[r] += b->Psi[r * s + i] * da[i];
      for (int c = 0; c < 3; c++)
        P[3 * r + c] += da[i] * Qi[3 * c + r];
    }
    double Qw[3];
    m3_mulv(Qw, Qi, wb);
    double wa = v3_dot(wb, Qw) - ww * m3_trace(Qi);
    for (int j = 0; j < s; j++) {
      /* sum m Phi_j x Phi_i = ax(C_ij - C_ji) = (X32, X13, X21) of X = C_ij - C_ji */
      const double *Cij = b->C + 9 * ((size_t)i * s + j);
      const double *Cji = b->C + 9 * ((size_t)j * s + i);
      double e[3] = {Cij[7] - Cji[7], Cij[2] - Cji[2], Cij[3] - Cji[3]};
      wa += 2.0 * da[j] * v3_dot(wb, e);
    }
    w[6 + i] = wa;
  }
  /* w_v = w x (w x A S1) + 2 w x (A u) */
  double AS1[3], t1[3], t2[3], Au[3], t3[3];
  m3_mulv(AS1, A, mo->S1);
  v3_cross(t1, om, AS1);
  v3_cross(t2, om, t1);
  m3_mulv(Au, A, u);
  v3_cross(t3, om, Au);
  for (int r = 0; r < 3; r++)
    w[r] = t2[r] + 2.0 * t3[r];
  /* w_w = A (wb x J wb + 2 (tr(P) wb - P wb)) */
  double Pw[3], trP = m3_trace(P), wwb[3];
  m3_mulv(Pw, P, wb);
  for (int r = 0; r < 3; r++)
    wwb[r] = wJw[r] + 2.0 * (trP * wb[r] - Pw[r]);
  m3_mulv(w + 3, A, wwb);
}

/* Rigid body (s = 0): the same M and w with the constant inertia J0 about the origin,
 * M = [[m E, -(A S0)~], [(A S0)~, A J0 A^T]], w = [w x (w x A S0); w x (A J0 A^T w)]. */
void fmb_body_terms_rigid(const fmb_body *b, const double *A, const double *V, double *M,
                          double *w) {
  double AJ[9], J[9], h[3];
  m3_mul(AJ, A, b->J0);
  for (int r = 0; r < 3; r++)
    for (int c = r; c < 3; c++)
      J[3 * r + c] = J[3 * c + r] =
          AJ[3 * r] * A[3 * c] + AJ[3 * r + 1] * A[3 * c + 1] + AJ[3 * r + 2] * A[3 * c + 2];
  m3_mulv(h, A, b->S0);
  double ms = b->mass;
  double Mr[36] = {ms,   0, 0,     0,    h[2],  -h[1], 0,     ms,    0,    -h[2], 0,    h[0],
                   0,    0, ms,    h[1], -h[0], 0,     0,     -h[2], h[1], J[0],  J[1], J[2],
                   h[2], 0, -h[0], J[3], J[4],  J[5],  -h[1], h[0],  0,    J[6],  J[7], J[8]};
  memcpy(M, Mr, sizeof Mr);
  const double *om = V + 3;
  double Jw[3], t1[3], t2[3];
  m3_mulv(Jw, J, om);
  v3_cross(w + 3, om, Jw);
  v3_cross(t1, om, h);
  v3_cross(t2, om, t1);
  v3_copy(w, t2);
}

double fmb_body_kinetic_energy(const fmb_body *b, const double *M, const double *V) {
  int n = b->dim;
  double T = 0;
  for (int r = 0; r < n; r++) {
    double Mv = 0;
    for (int c = 0; c < n; c++)
      Mv += M[r * n + c] * V[c];
    T += V[r] * Mv;
  }
  return 0.5 * T;
}
