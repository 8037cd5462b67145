/* Spring element in global axes (fe_elem3d.h): k = blockdiag(R diag(kt) R^T, R diag(kr) R^T)
 * on the six DOFs, K = [k, -k; -k, k] between the two nodes (u2 - u1 stretches it). */
#include <string.h>

#include "fe_elem3d.h"

void fe_spring_stiffness(const double kt[3], const double kr[3], const double R[9], double *K) {
  static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double *A = R ? R : identity;
  double k[6][6];
  memset(k, 0, sizeof k);
  for (int p = 0; p < 3; p++)
    for (int q = 0; q < 3; q++)
      for (int m = 0; m < 3; m++) { /* (R diag R^T)_pq = sum_m R_pm d_m R_qm */
        k[p][q] += A[3 * p + m] * kt[m] * A[3 * q + m];
        k[3 + p][3 + q] += A[3 * p + m] * kr[m] * A[3 * q + m];
      }
  for (int p = 0; p < 6; p++)
    for (int q = 0; q < 6; q++) {
      K[p * 12 + q] = K[(6 + p) * 12 + 6 + q] = k[p][q];
      K[p * 12 + 6 + q] = K[(6 + p) * 12 + q] = -k[p][q];
    }
}
