/* src/util/sym3_eigen.c: A = V diag(ev) V^T to rounding, V orthonormal and right-handed, on
 * random symmetric matrices, graded ones (moments over six decades, as thin links have) and
 * nearly repeated eigenvalues; a diagonal matrix comes back exactly, with V = E; a matrix
 * with known eigenvalues gives them. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "util/sym3_eigen.h"

static unsigned long long rng_state = 88172645463325252ULL;
static double urand(double lo, double hi) { /* xorshift64 */
  rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
  return lo + (hi - lo) * (double)(rng_state >> 11) / 9007199254740992.0;
}

/* R = A B (3x3 row-major); with ta, A^T B */
static void mul(const double *A, const double *B, double *R, int ta) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++)
        s += (ta ? A[3 * k + i] : A[3 * i + k]) * B[3 * k + j];
      R[3 * i + j] = s;
    }
}

/* A random rotation (a unit quaternion's matrix). */
static void random_rotation(double R[9]) {
  double q[4], n = 0;
  for (int k = 0; k < 4; k++)
    q[k] = urand(-1, 1), n += q[k] * q[k];
  for (int k = 0; k < 4; k++)
    q[k] /= sqrt(n);
  double w = q[0], x = q[1], y = q[2], z = q[3];
  double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                 2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                 2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  memcpy(R, r, sizeof r);
}

/* The largest |V D V^T - A| relative to max |A|, and of |V^T V - E|; det V. */
static void check_decomposition(const double A[9], double *rec, double *orth, double *det) {
  double V[9], ev[3], D[9] = {0}, T[9], B[9], size = 0;
  fmbi_sym3_eigen(A, V, ev);
  for (int k = 0; k < 3; k++)
    D[4 * k] = ev[k];
  double Vt[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      Vt[3 * i + j] = V[3 * j + i];
  mul(D, Vt, T, 0), mul(V, T, B, 0); /* V D V^T */
  *rec = 0, *orth = 0;
  for (int k = 0; k < 9; k++)
    *rec = fmax(*rec, fabs(B[k] - A[k])), size = fmax(size, fabs(A[k]));
  *rec /= size;
  mul(V, V, T, 1);
  for (int k = 0; k < 9; k++)
    *orth = fmax(*orth, fabs(T[k] - (k % 4 == 0)));
  *det = V[0] * (V[4] * V[8] - V[5] * V[7]) - V[1] * (V[3] * V[8] - V[5] * V[6]) +
         V[2] * (V[3] * V[7] - V[4] * V[6]);
}

/* A = R diag(d) R^T for random rotations R; moments d of kind 0 (moderate), 1 (graded), 2
 * (nearly repeated). */
static void check_family(const char *what, int kind) {
  double worst_rec = 0, worst_orth = 0;
  for (int s = 0; s < 2000; s++) {
    double R[9], d[9] = {0}, T[9], A[9];
    random_rotation(R);
    for (int k = 0; k < 3; k++)
      d[4 * k] = kind == 0   ? urand(0.1, 10)
                 : kind == 1 ? pow(10.0, urand(-6, 0))
                             : 2.0 + (k ? urand(-1e-9, 1e-9) : 0);
    mul(d, R, T, 1); /* D R^T = (R D)^T: A = R D R^T */
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        A[3 * i + j] = R[3 * i] * T[j] + R[3 * i + 1] * T[3 + j] + R[3 * i + 2] * T[6 + j];
    for (int i = 0; i < 3; i++) /* exactly symmetric */
      for (int j = 0; j < i; j++)
        A[3 * i + j] = A[3 * j + i];
    double rec, orth, det;
    check_decomposition(A, &rec, &orth, &det);
    worst_rec = fmax(worst_rec, rec), worst_orth = fmax(worst_orth, orth);
    CHECK(det > 0);
  }
  printf("%s: max |V D V^T - A| / max |A| = %.2e, max |V^T V - E| = %.2e\n", what, worst_rec,
         worst_orth);
  /* the rounding of a dozen or so rotations (about four sweeps) and of the products here */
  CHECK(worst_rec <= 16 * DBL_EPSILON);
  CHECK(worst_orth <= 16 * DBL_EPSILON);
}

static void test_diagonal(void) {
  const double A[9] = {0.05, 0, 0, 0, 3e-7, 0, 0, 0, 12.5};
  double V[9], ev[3];
  fmbi_sym3_eigen(A, V, ev);
  for (int k = 0; k < 9; k++)
    CHECK(V[k] == (k % 4 == 0));
  for (int k = 0; k < 3; k++)
    CHECK(ev[k] == A[4 * k]);
}

/* [[2 1 0] [1 2 0] [0 0 5]]: eigenvalues 1, 3 (axes (1, -1, 0)/sqrt 2, (1, 1, 0)/sqrt 2), 5. */
static void test_known(void) {
  const double A[9] = {2, 1, 0, 1, 2, 0, 0, 0, 5};
  double V[9], ev[3], s[3];
  fmbi_sym3_eigen(A, V, ev);
  memcpy(s, ev, sizeof s);
  if (s[0] > s[1]) {
    double t = s[0];
    s[0] = s[1], s[1] = t;
  }
  CHECK_NEAR(s[0], 1, 2 * DBL_EPSILON);
  CHECK_NEAR(s[1], 3, 4 * DBL_EPSILON);
  CHECK(ev[2] == 5 && V[8] == 1);
  for (int k = 0; k < 2; k++) /* the eigenvector of 3 is (1, 1, 0)/sqrt 2, up to sign */
    if (fabs(ev[k] - 3) < 1e-12) {
      CHECK_NEAR(fabs(V[k]), sqrt(0.5), 2 * DBL_EPSILON);
      CHECK_NEAR(V[3 + k], V[k], 2 * DBL_EPSILON);
    }
}

int main(void) {
  RUN_CASE(test_diagonal());
  RUN_CASE(test_known());
  RUN_CASE(check_family("random moments in [0.1, 10]", 0));
  RUN_CASE(check_family("graded moments in [1e-6, 1]", 1));
  RUN_CASE(check_family("moments 2, 2 +- 1e-9", 2));
  TEST_MAIN_END();
}
