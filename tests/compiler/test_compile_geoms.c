/* Display boxes (src/compiler/compile_geoms.c, fmb_model_equiv_box): for a rigid body whose
 * inertia has products (its principal axes rotated by a rotation Q from the body axes), the box
 * is the uniform box of the same mass and principal moments: its edges are those of the box the
 * inertia was made from, each along the principal axis that box had it along, the box centred
 * at the centroid; welded to a parent, it is carried into the owner's frame with the weld. */
#include <math.h>
#include <string.h>

#include "flexmb/flexmb.h"
#include "testutil.h"
#include "util/vec3.h"

static const double EDGE[3] = {0.8, 0.5, 0.2}; /* the box the inertia is made from (m) */
static const double MASS = 12.0;
static const double COM[3] = {0.1, -0.2, 0.3};

static void rotx(double *R, double t) {
  double r[9] = {1, 0, 0, 0, cos(t), -sin(t), 0, sin(t), cos(t)};
  memcpy(R, r, sizeof r);
}
static void roty(double *R, double t) {
  double r[9] = {cos(t), 0, sin(t), 0, 1, 0, -sin(t), 0, cos(t)};
  memcpy(R, r, sizeof r);
}

/* Q = Rz(0.4) Ry(-0.7) Rx(1.1): columns the box's axes in the body frame. */
static void rotation_q(double *Q) {
  double A[9], B[9], C[9], T[9];
  m3_rotz(A, cos(0.4), sin(0.4));
  roty(B, -0.7), rotx(C, 1.1);
  m3_mul(T, A, B);
  m3_mul(Q, T, C);
}

/* I = Q diag(I1, I2, I3) Q^T with I1 = m (b^2 + c^2) / 12, ... about the centroid. */
static void inertia_of_box(const double *Q, double *I) {
  double d[3];
  for (int k = 0; k < 3; k++) {
    double b = EDGE[(k + 1) % 3], c = EDGE[(k + 2) % 3];
    d[k] = MASS * (b * b + c * c) / 12.0;
  }
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) {
      I[3 * r + c] = 0;
      for (int k = 0; k < 3; k++)
        I[3 * r + c] += Q[3 * r + k] * d[k] * Q[3 * c + k];
    }
}

static void hinge(fmb_hinge_spec *h, const char *name, const char *parent, const char *child,
                  fmb_hinge_type type) {
  memset(h, 0, sizeof *h);
  strcpy(h->name, name), strcpy(h->parent, parent), strcpy(h->child, child);
  h->type = type;
  h->D0[0] = h->D0[4] = h->D0[8] = 1;
  strcpy(h->coord[0], "q1");
}

/* Body B1, with the rotated inertia, on a revolute hinge from B0; with weld, B2 (inertia
 * without products) is on that hinge instead and carries B1 through a fixed hinge (D0, p, a). */
static fmb_model *compile(int weld, const double *D0, const double *p, const double *a) {
  fmb_body_spec b[2];
  fmb_hinge_spec h[2];
  memset(b, 0, sizeof b);
  double Q[9];
  rotation_q(Q);
  strcpy(b[0].name, "B1");
  b[0].mass = MASS;
  inertia_of_box(Q, b[0].inertia);
  v3_copy(b[0].com, COM);
  strcpy(b[1].name, "B2");
  b[1].mass = 3.0;
  b[1].inertia[0] = b[1].inertia[4] = b[1].inertia[8] = 0.5; /* its display box: 1 m cube */
  hinge(&h[0], "H1", "B0", weld ? "B2" : "B1", FMB_HINGE_REVOLUTE);
  if (weld) {
    hinge(&h[1], "W", "B2", "B1", FMB_HINGE_FIXED);
    memcpy(h[1].D0, D0, sizeof h[1].D0), v3_copy(h[1].p, p), v3_copy(h[1].a, a);
  }
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "equiv_box");
  sp.n_bodies = 1 + weld, sp.n_hinges = 1 + weld, sp.bodies = b, sp.hinges = h;
  fmb_error err;
  fmb_model *m = fmb_model_compile(&sp, &err);
  if (!m)
    printf("compile: %s\n", err.msg);
  return m;
}

/* The box of B1 in its owner's frame, expected at centre c with axes W Q (W the weld's
 * rotation, the identity without one). */
static void check_box(const fmb_geom *g, const double *W, const double *c) {
  double Q[9], WQ[9];
  rotation_q(Q);
  m3_mul(WQ, W, Q);
  CHECK(g->kind == FMB_GEOM_BOX && g->collision == 0 && strcmp(g->name, "B1") == 0);
  for (int r = 0; r < 3; r++)
    CHECK_NEAR(g->pos[r], c[r], 1e-14);
  double RtR[9], det;
  m3_mul_bt(RtR, g->R, g->R); /* R R^T = E */
  for (int k = 0; k < 9; k++)
    CHECK_NEAR(RtR[k], k % 4 == 0 ? 1.0 : 0.0, 1e-13);
  double c01[3], col[3][3];
  for (int k = 0; k < 3; k++)
    for (int r = 0; r < 3; r++)
      col[k][r] = g->R[3 * r + k];
  v3_cross(c01, col[0], col[1]);
  det = v3_dot(c01, col[2]);
  CHECK_NEAR(det, 1.0, 1e-13); /* a rotation, not a reflection */
  int used[3] = {0, 0, 0};
  for (int k = 0; k < 3; k++) { /* box axis k is along one axis j of W Q, with edge EDGE[j] */
    int j = -1;
    for (int i = 0; i < 3; i++) {
      double wq[3] = {WQ[i], WQ[3 + i], WQ[6 + i]};
      if (fabs(fabs(v3_dot(col[k], wq)) - 1.0) < 1e-12)
        j = i;
    }
    CHECK(j >= 0);
    if (j < 0)
      continue;
    used[j]++;
    CHECK_NEAR(g->size[k], EDGE[j], 1e-12);
  }
  CHECK(used[0] == 1 && used[1] == 1 && used[2] == 1);
}

static void test_rotated_inertia(void) {
  fmb_model *m = compile(0, NULL, NULL, NULL);
  CHECK(m != NULL);
  if (!m)
    return;
  CHECK(fmb_model_nequiv_box(m) == 1 && fmb_model_equiv_box_body(m, 0) == 0);
  double E[9];
  m3_identity(E);
  if (fmb_model_nequiv_box(m) == 1)
    check_box(fmb_model_equiv_box(m, 0), E, COM);
  CHECK(fmb_model_equiv_box(m, 1) == NULL && fmb_model_equiv_box_body(m, 1) == FMB_BAD_INDEX);
  fmb_model_free(m);
}

/* B1 welded to B2 by (D0, p, a): in B2's frame B1's origin is at p + D0 a and its axes are
 * D0's columns (conventions §3, r_j = r_i + A_0i p + A_0j a), so the box centre is
 * p + D0 (a + com) and its axes D0 Q. B2's own box (a 1 m cube, no products) comes first. */
static void test_welded(void) {
  double D0[9], p[3] = {0.5, 0.0, -0.25}, a[3] = {0.0, 0.3, 0.1}, c[3], t[3];
  rotx(D0, 0.3);
  fmb_model *m = compile(1, D0, p, a);
  CHECK(m != NULL);
  if (!m)
    return;
  CHECK(fmb_model_nbody(m) == 1 && fmb_model_nequiv_box(m) == 2);
  v3_add(t, a, COM);
  m3_mulv(c, D0, t);
  v3_add(c, c, p);
  for (int k = 0; k < fmb_model_nequiv_box(m); k++) {
    const fmb_geom *g = fmb_model_equiv_box(m, k);
    CHECK(fmb_model_equiv_box_body(m, k) == 0);
    if (strcmp(g->name, "B1") == 0)
      check_box(g, D0, c);
    else
      for (int r = 0; r < 3; r++)
        CHECK_NEAR(g->size[r], 1.0, 1e-14); /* a^2 = 6 (0.5 + 0.5 - 0.5) / 3 */
  }
  fmb_model_free(m);
}

int main(void) {
  RUN_CASE(test_rotated_inertia());
  RUN_CASE(test_welded());
  TEST_MAIN_END();
}
