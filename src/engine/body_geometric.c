/* Geometric stiffening of a flexible body (docs/stiffening.md): the modal geometric
 * stiffness of the inertial load cases, K_G(omega, omega-dot, a_0) a, entered through the
 * kinetic energy so that every path takes it from M_i and w_i alike and energy and momentum
 * stay exact.
 *
 * Derivation. A linear mode shape misses the second-order (foreshortening) displacement
 * u2_k = 1/2 sum_ij G_k,ij a_i a_j of node k. The geometric stiffness of a load state f_k
 * (dead loads on the nodes) is the Hessian of its potential:  K_G[f]_ij = -sum_k f_k . G_k,ij,
 * which the FE tool computes from the stress state of f (the modal file's load cases,
 * docs/modal_format.md). The kinetic energy T = 1/2 sum m_k |v_k|^2 with s_k = s_k0 + Phi_k a
 * + u2_k, kept to the terms of second order in the elastic variables that involve u2, is
 *   Delta T = v . (w x A dS) + v . A Gt(a) da + 1/2 wb^T dJ wb + wb . Gr(a) da
 * with the load-case matrices Kt_e (unit acceleration of the frame along e: f_k = -m_k e),
 * Kr_e (unit angular acceleration about e: f_k = -m_k e x s_k0) and Kw_pq (the centrifugal
 * load f_k = -m_k w x (w x s_k0), coefficient of w_p w_q):
 *   dS_e = 1/2 a^T Kt_e a  (= sum m_k u2_k),   Gt(a)_ei = (Kt_e a)_i,   Gr(a)_ei = (Kr_e a)_i,
 *   1/2 wb^T dJ wb = -1/2 a^T K_G(wb) a,  K_G(wb) = sum_{p<=q} w_p w_q Kw_pq,
 * i.e. dJ_pp = -a^T Kw_pp a, dJ_pq = -1/2 a^T Kw_pq a. Delta T adds to M_i
 *   M_vw += -(A dS)~,  M_va += A Gt,  M_ww += A dJ A^T,  M_wa += A Gr   (and the transposes)
 * and the equations of motion of Delta T (Lagrange for a; for v, w the momentum balances
 * d/dt p = F, d/dt h + v x p = N about the moving origin, as body_inertia.c) add to w_i
 *   w_v += w x (w x A dS) + 2 w x (A Gt da) + A (da^T Kt da)
 *   w_w += w x (A dJ A^T w) + A ddJ wb + w x (A Gr da) + A (da^T Kr da)
 *   w_a += K_G(wb) a
 * with ddJ = d/dt dJ (ddJ_pp = -2 da^T Kw_pp a, ddJ_pq = -da^T Kw_pq a). In the modal rows
 * the coupling M_av V-dot gives (Kt_e a) A^T v-dot + (Kr_e a) A^T w-dot: together the elastic
 * force gains K_G(w, w-dot, a_0) a, the frame's acceleration a_0 = A^T v-dot and angular
 * acceleration and velocity in body components, on every path. The conserved energy with zero
 * inputs is 1/2 V^T M V + 1/2 a^T K a with this M: the kinetic energy carries the geometric
 * term -1/2 a^T K_G(wb) a (outputs.c takes it from M). */
#include <string.h>

#include "engine/body_inertia.h"
#include "util/vec3.h"

/* kg[l] (s x s) times x into out[l] (s), for l in [0, FMB_KG_INERTIAL) */
static void load_case_products(const fmbi_body *b, const double *x, double *out) {
  int s = b->nmodes;
  for (int l = 0; l < FMB_KG_INERTIAL; l++) {
    const double *K = b->kg + (size_t)l * s * s;
    double *o = out + (size_t)l * s;
    for (int i = 0; i < s; i++) {
      double sum = 0.0;
      for (int j = 0; j < s; j++)
        sum += K[i * s + j] * x[j];
      o[i] = sum;
    }
  }
}

static double dot_n(const double *x, const double *y, int n) {
  double sum = 0.0;
  for (int i = 0; i < n; i++)
    sum += x[i] * y[i];
  return sum;
}

/* dJ (symmetric, body frame) from the six centrifugal quadratic forms c_l = x^T Kw_l y with
 * the order xx, yy, zz, xy, yz, zx: dJ_pp = -f c_pp, dJ_pq = -f/2 c_pq. */
static void inertia_change(const double c[6], double f, double *dJ) {
  dJ[0] = -f * c[0], dJ[4] = -f * c[1], dJ[8] = -f * c[2];
  dJ[1] = dJ[3] = -0.5 * f * c[3];
  dJ[5] = dJ[7] = -0.5 * f * c[4];
  dJ[2] = dJ[6] = -0.5 * f * c[5];
}

void fmbi_body_geometric_moments(const fmbi_body *b, const double *a, fmbi_body_moments_t *mo) {
  int s = b->nmodes;
  load_case_products(b, a, mo->kga);
  double c[6];
  for (int l = 0; l < 6; l++)
    c[l] = dot_n(a, mo->kga + (size_t)(FMB_KG_OMEGA + l) * s, s);
  inertia_change(c, 1.0, mo->dJ);
  for (int e = 0; e < 3; e++)
    mo->dS[e] = 0.5 * dot_n(a, mo->kga + (size_t)(FMB_KG_ACCEL + e) * s, s);
}

/* A [3 x s body-frame matrix, rows e = kga + (base + e) s] column i */
static void column(const double *A, const double *kga, int base, int s, int i, double *out) {
  double x[3] = {kga[(size_t)base * s + i], kga[(size_t)(base + 1) * s + i],
                 kga[(size_t)(base + 2) * s + i]};
  m3_mulv(out, A, x);
}

void fmbi_body_geometric_mass(const fmbi_body *b, const double *A, const fmbi_body_moments_t *mo,
                              double *M) {
  int s = b->nmodes, n = b->dim;
  double AdS[3], AJ[9], AJAt[9];
  m3_mulv(AdS, A, mo->dS);
  m3_mul(AJ, A, mo->dJ);
  m3_mul_bt(AJAt, AJ, A);
  double x = AdS[0], y = AdS[1], z = AdS[2];
  double Sk[9] = {0, -z, y, z, 0, -x, -y, x, 0}; /* (A dS)~ */
  for (int r = 0; r < 3; r++)
    for (int q = 0; q < 3; q++) {
      M[(3 + r) * n + 3 + q] += AJAt[3 * r + q];
      M[r * n + 3 + q] -= Sk[3 * r + q];
      M[(3 + r) * n + q] += Sk[3 * r + q];
    }
  for (int i = 0; i < s; i++) {
    double gt[3], gr[3];
    column(A, mo->kga, FMB_KG_ACCEL, s, i, gt);
    column(A, mo->kga, FMB_KG_ALPHA, s, i, gr);
    for (int r = 0; r < 3; r++) {
      M[r * n + 6 + i] += gt[r];
      M[(6 + i) * n + r] += gt[r];
      M[(3 + r) * n + 6 + i] += gr[r];
      M[(6 + i) * n + 3 + r] += gr[r];
    }
  }
}

/* w_a += K_G(wb) a = sum_l coef_l(wb) Kw_l a (the symmetric Kw_l: a^T Kw_l a's gradient / 2) */
static void modal_rows(const fmbi_body *b, const fmbi_body_moments_t *mo, const double *wb,
                       double *w) {
  int s = b->nmodes;
  double coef[6] = {wb[0] * wb[0], wb[1] * wb[1], wb[2] * wb[2],
                    wb[0] * wb[1], wb[1] * wb[2], wb[2] * wb[0]};
  for (int l = 0; l < 6; l++) {
    const double *ka = mo->kga + (size_t)(FMB_KG_OMEGA + l) * s;
    for (int i = 0; i < s; i++)
      w[6 + i] += coef[l] * ka[i];
  }
}

void fmbi_body_geometric_quadratic(const fmbi_body *b, const double *A,
                                   const fmbi_body_moments_t *mo, const double *V, double *w,
                                   double *work) {
  int s = b->nmodes;
  const double *om = V + 3, *da = V + 6;
  double wb[3];
  m3_tmulv(wb, A, om);
  modal_rows(b, mo, wb, w);
  /* da^T K_l da and da^T Kw_l a */
  load_case_products(b, da, work);
  double qt[3], qr[3], c[6], ddJ[9];
  for (int e = 0; e < 3; e++) {
    qt[e] = dot_n(da, work + (size_t)(FMB_KG_ACCEL + e) * s, s);
    qr[e] = dot_n(da, work + (size_t)(FMB_KG_ALPHA + e) * s, s);
  }
  for (int l = 0; l < 6; l++)
    c[l] = dot_n(mo->a, work + (size_t)(FMB_KG_OMEGA + l) * s, s);
  inertia_change(c, 2.0, ddJ);
  /* Gt da, Gr da in body components: (Kt_e a) . da */
  double gt[3], gr[3];
  for (int e = 0; e < 3; e++) {
    gt[e] = dot_n(mo->kga + (size_t)(FMB_KG_ACCEL + e) * s, da, s);
    gr[e] = dot_n(mo->kga + (size_t)(FMB_KG_ALPHA + e) * s, da, s);
  }
  double AdS[3], t1[3], t2[3], Agt[3], t3[3], Aqt[3];
  m3_mulv(AdS, A, mo->dS);
  v3_cross(t1, om, AdS);
  v3_cross(t2, om, t1);
  m3_mulv(Agt, A, gt);
  v3_cross(t3, om, Agt);
  m3_mulv(Aqt, A, qt);
  for (int r = 0; r < 3; r++)
    w[r] += t2[r] + 2.0 * t3[r] + Aqt[r];
  /* body frame: wb x (dJ wb) + ddJ wb + wb x gr + qr, then rotated */
  double Jw[3], u[3], Dw[3], wg[3];
  m3_mulv(Jw, mo->dJ, wb);
  v3_cross(u, wb, Jw);
  m3_mulv(Dw, ddJ, wb);
  v3_cross(wg, wb, gr);
  for (int r = 0; r < 3; r++)
    u[r] += Dw[r] + wg[r] + qr[r];
  double Au[3];
  m3_mulv(Au, A, u);
  for (int r = 0; r < 3; r++)
    w[3 + r] += Au[r];
}
