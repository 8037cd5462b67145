/* Hinge kinematics (src/hinges.c): forward kinematics of spec §9, and the velocity and
 * acceleration recursions (eq. 46-54, 70-75) against finite differences of the positions. */
#include <math.h>
#include <string.h>

#include "model_internal.h"
#include "stages.h"
#include "testmodels.h"
#include "testutil.h"
#include "vec3.h"

#define DEG (M_PI / 180.0)

static void test_forward_kinematics(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  double th[7] = {7.675, 90.372, -86.418, 98.283, 75.378, -97.684, 87.218}; /* eq. 131 */
  double *s = fmb_data_state(d);
  memset(s, 0, sizeof(double) * (size_t)fmb_model_nstate(m));
  for (int k = 0; k < 7; k++) {
    char nm[16];
    snprintf(nm, sizeof nm, "theta%d", k + 1);
    s[fmb_model_find_coord(m, nm)] = th[k] * DEG;
  }
  fmb_outputs o;
  fmb_error err;
  CHECK(fmb_outputs_eval(m, d, &o, &err) == FMB_OK);
  /* spec §9: end effector at [2.90, 3.95, 2.00] m in O1 (base at the origin, Psi = 0) */
  CHECK_NEAR(o.ee_pos[0], 2.90, 1e-4);
  CHECK_NEAR(o.ee_pos[1], 3.95, 1e-4);
  CHECK_NEAR(o.ee_pos[2], 2.00, 1e-4);
  /* target centroid C'10 = E + A_0,10' [1.8, 0, 0], A_0,10' = A_0,10 P1 */
  double pos[3], A[9];
  int b10 = fmb_model_find_body(m, "B10");
  fmb_data_body_pose(d, b10, pos, A);
  const double P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0};
  double At[9], off[3], c[3];
  m3_mul(At, A, P1);
  double x[3] = {1.8, 0, 0};
  m3_mulv(off, At, x);
  v3_add(c, o.ee_pos, off);
  CHECK_NEAR(c[0], 4.70, 1e-4);
  CHECK_NEAR(c[1], 3.95, 1e-4);
  CHECK_NEAR(c[2], 2.00, 1e-4);
  /* and the target frame is parallel to O1 (to the paper's rounding of the angles) */
  double dev = 0;
  for (int i = 0; i < 9; i++)
    dev = fmax(dev, fabs(At[i] - (i % 4 == 0 ? 1.0 : 0.0)));
  CHECK(dev < 1e-4);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* Positions at y; velocities V and accelerations G ÿ + g^ at (y, ẏ, ÿ). */
static void kin_at(const fmb_model *m, fmb_data *d, const double *y, const double *yd) {
  fmb_error err;
  fmb_stage_kinematics(m, d, y, yd, 0, &err);
}

static void test_recursions(const char *model) {
  fmb_model *m = tm_load(model);
  CHECK(m != NULL);
  if (!m)
    return;
  /* G and g^ of eq. 79-80 are formed by the term-by-term assembly */
  fmb_options o;
  fmb_options_default(&o);
  o.assembly = FMB_ASSEMBLY_JOURDAIN;
  fmb_data *d = fmb_data_create(m, &o, NULL);
  int ny = m->ny, n = m->n, nv = m->nvel;
  double *s = calloc((size_t)m->nstate, sizeof(double)), *ds = calloc((size_t)m->nstate, 8);
  double *y = calloc((size_t)ny, 8), *yd = calloc((size_t)ny, 8), *ydd = calloc((size_t)ny, 8);
  double *Vp = calloc((size_t)nv, 8), *Vm = calloc((size_t)nv, 8), *V0 = calloc((size_t)nv, 8);
  double *acc = calloc((size_t)nv, 8);
  double *rp = calloc(3 * (size_t)n, 8), *rm = calloc(3 * (size_t)n, 8);
  double *Ap = calloc(9 * (size_t)n, 8), *Am = calloc(9 * (size_t)n, 8);
  double *A0 = calloc(9 * (size_t)n, 8);
  double worst_v = 0, worst_w = 0, worst_a = 0;
  for (int trial = 0; trial < 5; trial++) {
    tm_random_state(m, s, 1.0, 0.7);
    for (int i = 0; i < ny; i++)
      y[i] = s[i], yd[i] = s[ny + i], ydd[i] = tm_rand();
    /* V and g^ + G ÿ at the state */
    fmb_error err;
    CHECK(fmb_forward(m, d, 0, s, ds, &err) == FMB_OK);
    memcpy(V0, d->V, sizeof(double) * (size_t)nv);
    memcpy(A0, d->A, sizeof(double) * 9 * (size_t)n);
    for (int j = 0; j < n; j++) {
      const fmb_body *b = &m->body[j];
      for (int r = 0; r < b->dim; r++) {
        double a = d->ghat[b->voff + r];
        for (int c = 0; c < m->ncol[j]; c++)
          a += d->G[m->goff[j] + r * m->ncol[j] + c] * ydd[m->cols[m->col_off[j] + c]];
        acc[b->voff + r] = a;
      }
    }
    /* central differences along y(t) = y + ẏ t + ÿ t²/2 */
    double h = 1e-5;
    double *yy = calloc((size_t)ny, 8), *vv = calloc((size_t)ny, 8);
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      double t = sgn * h;
      for (int i = 0; i < ny; i++)
        yy[i] = y[i] + yd[i] * t + 0.5 * ydd[i] * t * t, vv[i] = yd[i] + ydd[i] * t;
      kin_at(m, d, yy, vv);
      memcpy(sgn > 0 ? Vp : Vm, d->V, sizeof(double) * (size_t)nv);
      memcpy(sgn > 0 ? rp : rm, d->r, sizeof(double) * 3 * (size_t)n);
      memcpy(sgn > 0 ? Ap : Am, d->A, sizeof(double) * 9 * (size_t)n);
    }
    free(yy);
    free(vv);
    for (int j = 0; j < n; j++) {
      const fmb_body *b = &m->body[j];
      for (int r = 0; r < 3; r++) { /* v = dr/dt */
        double fd = (rp[3 * j + r] - rm[3 * j + r]) / (2 * h);
        worst_v = fmax(worst_v, fabs(fd - V0[b->voff + r]) / (1 + fabs(fd)));
      }
      /* w~ = dA/dt A^T */
      double dA[9], W[9];
      for (int q = 0; q < 9; q++)
        dA[q] = (Ap[9 * j + q] - Am[9 * j + q]) / (2 * h);
      m3_mul_bt(W, dA, A0 + 9 * j);
      double w[3] = {W[7], W[2], W[3]};
      for (int r = 0; r < 3; r++)
        worst_w = fmax(worst_w, fabs(w[r] - V0[b->voff + 3 + r]) / (1 + fabs(w[r])));
      for (int r = 0; r < b->dim; r++) { /* dV/dt = G ÿ + g^ (eq. 77) */
        double fd = (Vp[b->voff + r] - Vm[b->voff + r]) / (2 * h);
        worst_a = fmax(worst_a, fabs(fd - acc[b->voff + r]) / (1 + fabs(fd)));
      }
    }
  }
  fprintf(stderr, "%s: worst rel. error v %.2e, omega %.2e, dV/dt %.2e\n", model, worst_v, worst_w,
          worst_a);
  CHECK(worst_v < 1e-8);
  CHECK(worst_w < 1e-8);
  CHECK(worst_a < 1e-7);
  free(s), free(ds), free(y), free(yd), free(ydd), free(Vp), free(Vm), free(V0), free(acc);
  free(rp), free(rm), free(Ap), free(Am), free(A0);
  fmb_data_free(d);
  fmb_model_free(m);
}

int main(void) {
  test_forward_kinematics();
  test_recursions("models/pre_impact_rigid.yaml");
  test_recursions("models/post_impact_rigid.yaml");
  TEST_MAIN_END();
}
