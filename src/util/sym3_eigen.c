/* Cyclic Jacobi for a symmetric 3x3 matrix (Golub & Van Loan, Matrix Computations, §8.5; the
 * rotation as in Rutishauser's routine). Each rotation J in the (p, q) plane, J_pp = J_qq = c,
 * J_pq = s = -J_qp, makes a'_pq = 0 in A' = J^T A J: with theta = (a_qq - a_pp) / (2 a_pq),
 * t = s / c is the smaller root of t^2 + 2 theta t - 1 = 0,
 *   t = sign(theta) / (|theta| + sqrt(theta^2 + 1)),  c = 1 / sqrt(t^2 + 1),  s = t c,
 * and then a'_pp = a_pp - t a_pq, a'_qq = a_qq + t a_pq, a'_rp = c a_rp - s a_rq,
 * a'_rq = s a_rp + c a_rq (r the third index), V' = V J. An a_pq with
 * |a_pq| <= eps/2 sqrt(|a_pp a_qq|) is set to zero instead (the threshold of Demmel and
 * Veselić, which keeps the eigenvalues to high relative accuracy): dropping it changes A by
 * less than its rounding. The sweeps end when every off-diagonal element is zero; Jacobi
 * converges quadratically, 3x3 matrices in about four sweeps. Every J is a rotation
 * (det J = c^2 + s^2 = 1), so V is right-handed. */
#include "util/sym3_eigen.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* The rotation in the (p, q) plane; 1 if it changed a (a_pq was not already negligible). */
static int rotate(double a[9], double V[9], int p, int q) {
  int r = 3 - p - q;
  double apq = a[3 * p + q], app = a[4 * p], aqq = a[4 * q];
  if (apq == 0)
    return 0;
  if (fabs(apq) <= 0.5 * DBL_EPSILON * sqrt(fabs(app * aqq))) {
    a[3 * p + q] = a[3 * q + p] = 0;
    return 0;
  }
  double theta = (aqq - app) / (2 * apq);
  double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
  double c = 1 / sqrt(t * t + 1), s = t * c;
  double arp = a[3 * r + p], arq = a[3 * r + q];
  a[4 * p] = app - t * apq, a[4 * q] = aqq + t * apq;
  a[3 * p + q] = a[3 * q + p] = 0;
  a[3 * r + p] = a[3 * p + r] = c * arp - s * arq;
  a[3 * r + q] = a[3 * q + r] = s * arp + c * arq;
  for (int k = 0; k < 3; k++) {
    double vp = V[3 * k + p], vq = V[3 * k + q];
    V[3 * k + p] = c * vp - s * vq, V[3 * k + q] = s * vp + c * vq;
  }
  return 1;
}

void fmbi_sym3_eigen(const double A[9], double V[9], double ev[3]) {
  double a[9];
  memcpy(a, A, sizeof a);
  a[3] = a[1], a[6] = a[2], a[7] = a[5]; /* symmetric from the upper triangle */
  static const double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(V, E, sizeof E);
  for (int sweep = 0; sweep < 32; sweep++) {
    /* a sweep without a rotation left every off-diagonal element zero */
    if (rotate(a, V, 0, 1) + rotate(a, V, 0, 2) + rotate(a, V, 1, 2) == 0)
      break;
  }
  for (int k = 0; k < 3; k++)
    ev[k] = a[4 * k];
}
