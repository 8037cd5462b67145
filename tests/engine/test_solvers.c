/* Linear solvers (src/engine/solver_gauss.c, src/engine/solver_cholesky.c): complete-pivot Gauss
 * with iterative refinement (§4.1.2) against Cholesky and against known solutions. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/flexmb.h"
#include "testmodels.h"
#include "testutil.h"

static void random_spd(int n, double *A) {
  double *B = malloc(sizeof(double) * (size_t)n * n);
  for (int i = 0; i < n * n; i++)
    B[i] = tm_rand();
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double s = i == j ? n : 0;
      for (int k = 0; k < n; k++)
        s += B[i * n + k] * B[j * n + k];
      A[i * n + j] = s;
    }
  free(B);
}

static void test_agree(int n) {
  double *A = malloc(sizeof(double) * (size_t)n * n), *x = malloc(sizeof(double) * n);
  double *b = malloc(sizeof(double) * n), *xg = malloc(sizeof(double) * n);
  double *xc = malloc(sizeof(double) * n), *w = malloc(sizeof(double) * ((size_t)n * n + 4 * n));
  int *iw = malloc(sizeof(int) * 2 * n), it = 0;
  random_spd(n, A);
  for (int i = 0; i < n; i++)
    x[i] = tm_rand();
  for (int i = 0; i < n; i++) {
    b[i] = 0;
    for (int j = 0; j < n; j++)
      b[i] += A[i * n + j] * x[j];
  }
  CHECK(fmb_solve_gauss(n, A, b, xg, 1e-14, 20, w, iw, &it) == FMB_OK);
  CHECK(it >= 1);
  CHECK(fmb_solve_cholesky(n, A, b, xc, w) == FMB_OK);
  double eg = 0, ec = 0;
  for (int i = 0; i < n; i++) {
    eg = fmax(eg, fabs(xg[i] - x[i]));
    ec = fmax(ec, fabs(xg[i] - xc[i]));
  }
  CHECK(eg < 1e-12);
  CHECK(ec < 1e-12);
  free(A), free(x), free(b), free(xg), free(xc), free(w), free(iw);
}

/* Complete pivoting handles a zero leading entry and a non-symmetric matrix */
static void test_pivoting(void) {
  double A[9] = {0, 2, 1, 1, 0, 3, 4, 1, 0}, x[3] = {1, -2, 3}, b[3], xs[3];
  double w[9 + 12];
  int iw[6], it;
  for (int i = 0; i < 3; i++)
    b[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
  CHECK(fmb_solve_gauss(3, A, b, xs, 1e-15, 10, w, iw, &it) == FMB_OK);
  for (int i = 0; i < 3; i++)
    CHECK_NEAR(xs[i], x[i], 1e-14);
  /* Cholesky rejects a matrix that is not positive definite */
  double S[4] = {1, 2, 2, 1}, bs[2] = {1, 1}, xc[2], wc[4];
  CHECK(fmb_solve_cholesky(2, S, bs, xc, wc) == FMB_ERR_NUMERIC);
  /* singular matrix is an error, not garbage */
  double Z[9] = {1, 2, 3, 2, 4, 6, 1, 0, 1};
  CHECK(fmb_solve_gauss(3, Z, b, xs, 1e-12, 10, w, iw, &it) == FMB_ERR_NUMERIC);
  /* refinement that cannot reach eps within the cap is an error */
  double H[16];
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      H[4 * i + j] = 1.0 / (i + j + 1);
  double bh[4] = {1, 1, 1, 1}, xh[4], wh[16 + 16];
  int iwh[8];
  CHECK(fmb_solve_gauss(4, H, bh, xh, 0.0, 3, wh, iwh, &it) == FMB_ERR_NUMERIC);
  CHECK(it == 3);
}

/* The two solvers agree on the Z of a shipped model */
static void test_on_Z(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_options og, oc;
  fmb_options_default(&og);
  oc = og;
  oc.solver = FMB_SOLVER_CHOLESKY;
  fmb_data *dg = fmb_data_create(m, &og, NULL), *dc = fmb_data_create(m, &oc, NULL);
  int ns = fmb_model_nstate(m), ny = fmb_model_ny(m);
  double *s = calloc((size_t)ns, 8), *a = calloc((size_t)ns, 8), *c = calloc((size_t)ns, 8);
  double worst = 0;
  for (int tr = 0; tr < 20; tr++) {
    tm_random_state(m, s, 1.0, 1.0);
    fmb_error err;
    CHECK(fmb_forward(m, dg, 0, s, a, &err) == FMB_OK);
    CHECK(fmb_forward(m, dc, 0, s, c, &err) == FMB_OK);
    double sc = 0;
    for (int i = 0; i < ny; i++)
      sc = fmax(sc, fabs(a[ny + i]));
    for (int i = 0; i < ny; i++)
      worst = fmax(worst, fabs(a[ny + i] - c[ny + i]) / sc);
  }
  fprintf(stderr, "gauss vs cholesky on Z: worst relative difference %.2e\n", worst);
  CHECK(worst < 1e-10);
  free(s), free(a), free(c);
  fmb_data_free(dg);
  fmb_data_free(dc);
  fmb_model_free(m);
}

int main(void) {
  RUN_CASE(test_agree(5));
  RUN_CASE(test_agree(29));
  RUN_CASE(test_agree(60));
  RUN_CASE(test_pivoting());
  RUN_CASE(test_on_Z());
  TEST_MAIN_END();
}
