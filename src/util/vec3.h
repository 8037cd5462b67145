/* Small dense 3-vector and 3x3 (row-major) helpers used by the kinematics and body terms. */
#ifndef FLEXMB_VEC3_H
#define FLEXMB_VEC3_H

#include <math.h>
#include <string.h>

static inline void v3_set(double *r, double x, double y, double z) {
  r[0] = x;
  r[1] = y;
  r[2] = z;
}
static inline void v3_copy(double *r, const double *a) {
  memcpy(r, a, 3 * sizeof(double));
}
static inline void v3_add(double *r, const double *a, const double *b) {
  r[0] = a[0] + b[0];
  r[1] = a[1] + b[1];
  r[2] = a[2] + b[2];
}
static inline void v3_sub(double *r, const double *a, const double *b) {
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}
static inline void v3_scale(double *r, const double *a, double s) {
  r[0] = a[0] * s;
  r[1] = a[1] * s;
  r[2] = a[2] * s;
}
/* r += s a */
static inline void v3_axpy(double *r, double s, const double *a) {
  r[0] += s * a[0];
  r[1] += s * a[1];
  r[2] += s * a[2];
}
static inline double v3_dot(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/* r = a x b (r may alias neither a nor b) */
static inline void v3_cross(double *r, const double *a, const double *b) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}
/* r = A x */
static inline void m3_mulv(double *r, const double *A, const double *x) {
  r[0] = A[0] * x[0] + A[1] * x[1] + A[2] * x[2];
  r[1] = A[3] * x[0] + A[4] * x[1] + A[5] * x[2];
  r[2] = A[6] * x[0] + A[7] * x[1] + A[8] * x[2];
}
/* r = A^T x */
static inline void m3_tmulv(double *r, const double *A, const double *x) {
  r[0] = A[0] * x[0] + A[3] * x[1] + A[6] * x[2];
  r[1] = A[1] * x[0] + A[4] * x[1] + A[7] * x[2];
  r[2] = A[2] * x[0] + A[5] * x[1] + A[8] * x[2];
}
/* R = A B (R may not alias) */
static inline void m3_mul(double *R, const double *A, const double *B) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      R[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}
/* R = A B^T */
static inline void m3_mul_bt(double *R, const double *A, const double *B) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      R[3 * i + j] =
          A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
}
static inline void m3_transpose(double *R, const double *A) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      R[3 * i + j] = A[3 * j + i];
}
static inline void m3_identity(double *R) {
  memset(R, 0, 9 * sizeof(double));
  R[0] = R[4] = R[8] = 1.0;
}
/* Rz(q) (eq. 30) */
static inline void m3_rotz(double *R, double c, double s) {
  R[0] = c;
  R[1] = -s;
  R[2] = 0;
  R[3] = s;
  R[4] = c;
  R[5] = 0;
  R[6] = 0;
  R[7] = 0;
  R[8] = 1;
}
static inline double m3_trace(const double *A) {
  return A[0] + A[4] + A[8];
}

#endif
