/* Every computational path agrees with the paper's reference path (eq. 98-102 assembly,
 * complete-pivot Gauss with refinement) on random states of every shipped model:
 * composite-body assembly (src/engine/composite.c), LAPACK Cholesky, the tree L^T D L
 * (src/engine/solver_tree.c) and the O(n) articulated-body path (src/engine/articulated.c), to
 * 1e-10 relative; the two assemblies give the same Z and z̄. */
#include <math.h>
#include <string.h>

#include "testmodels.h"
#include "testutil.h"

typedef struct {
  double *tau;
  int ny;
} tin;
static int inputs(double t, const double *s, double *tau, double *w, void *u) {
  (void)t, (void)s;
  tin *ti = u;
  memcpy(tau, ti->tau, sizeof(double) * (size_t)ti->ny);
  w[0] = 3.0, w[4] = -2.0; /* a wrench on the base, too */
  return 0;
}

static void check_compiled(fmb_model *m, const char *rel);

static void check_model(const char *rel) {
  fmb_model *m = tm_load(rel);
  CHECK(m != NULL);
  if (m)
    check_compiled(m, rel);
}

/* A synthetic system the shipped models do not exercise: a flexible body on a free hinge
 * (a tree of its own), a flexible child whose modes move its hinge point, and a rigid link
 * with an offset centroid. */
static void check_synthetic(void) {
  fmb_modal *md[2];
  int nn[2] = {20, 30}, ss[2] = {4, 3}; /* the free flexible body: 6 + 4 > 8 coordinates */
  for (int q = 0; q < 2; q++) {
    md[q] = fmb_modal_alloc(nn[q], ss[q]);
    for (int k = 0; k < nn[q]; k++) {
      md[q]->node_mass[k] = 0.5 + 0.3 * tm_rand();
      for (int c = 0; c < 3; c++)
        md[q]->node_pos[3 * k + c] = tm_rand();
      for (int c = 0; c < 3 * ss[q]; c++)
        md[q]->phi[(size_t)k * 3 * ss[q] + c] = 0.2 * tm_rand();
    }
    for (int i = 0; i < ss[q]; i++)
      md[q]->freq_hz[i] = 1 + i, md[q]->zeta[i] = 0.01;
  }
  for (int c = 0; c < 3 * ss[1]; c++)
    md[1]->phi_t[c] = 0.1 * tm_rand(), md[1]->phi_r[c] = 0.2 * tm_rand();
  static const int par[4] = {0, 1, 1, 0};
  static const fmb_hinge_type ty[4] = {FMB_HINGE_FREE, FMB_HINGE_REVOLUTE, FMB_HINGE_REVOLUTE,
                                       FMB_HINGE_FREE};
  fmb_model_spec *sp = fmb_model_spec_tree(4, par, ty, "synthetic");
  CHECK(sp != NULL);
  if (!sp)
    return;
  fmb_body_spec *b = sp->bodies;
  fmb_hinge_spec *h = sp->hinges;
  b[0].mass = 20, b[0].inertia[0] = 3, b[0].inertia[4] = 4, b[0].inertia[8] = 5;
  b[1].modal = fmb_modal_ref(md[1]); /* hinge-moving modes */
  b[2].mass = 4, b[2].inertia[0] = 1, b[2].inertia[4] = 1.5, b[2].inertia[8] = 2;
  b[2].com[1] = 0.3;
  b[3].modal = fmb_modal_ref(md[0]); /* free flexible body */
  h[1].p[2] = 0.5, h[2].p[0] = 0.4, h[2].a[2] = 0.2;
  fmb_error err;
  fmb_model *m = fmb_model_compile(sp, &err);
  fmb_model_spec_free(sp);
  CHECK(m != NULL);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  if (m)
    check_compiled(m, "synthetic (free flexible body, hinge-moving modes)");
  fmb_modal_free(md[0]);
  fmb_modal_free(md[1]);
}

static void check_compiled(fmb_model *m, const char *rel) {
  int ny = fmb_model_ny(m), ns = fmb_model_nstate(m);
  struct {
    fmb_assembly_kind a;
    fmb_solver_kind s;
  } paths[6] = {
      {FMB_ASSEMBLY_JOURDAIN, FMB_SOLVER_GAUSS},     {FMB_ASSEMBLY_COMPOSITE, FMB_SOLVER_GAUSS},
      {FMB_ASSEMBLY_COMPOSITE, FMB_SOLVER_CHOLESKY}, {FMB_ASSEMBLY_COMPOSITE, FMB_SOLVER_TREE},
      {FMB_ASSEMBLY_JOURDAIN, FMB_SOLVER_TREE},      {FMB_ASSEMBLY_ARTICULATED, FMB_SOLVER_GAUSS}};
  fmb_data *d[6];
  double *tau = calloc((size_t)ny, 8);
  tin ti = {tau, ny};
  for (int p = 0; p < 6; p++) {
    fmb_options o;
    fmb_options_default(&o);
    o.assembly = paths[p].a;
    o.solver = paths[p].s;
    d[p] = fmb_data_create(m, &o, NULL);
    fmb_data_set_input(d[p], inputs, &ti);
  }
  double *s = calloc((size_t)ns, 8), *ref = calloc((size_t)ns, 8), *x = calloc((size_t)ns, 8);
  double worst[6] = {0}, zworst = 0;
  for (int tr = 0; tr < 10; tr++) {
    tm_random_state(m, s, 1.0, 1.0);
    for (int i = 0; i < ny; i++)
      tau[i] = 5 * tm_rand();
    fmb_error err;
    CHECK(fmb_forward(m, d[0], 0, s, ref, &err) == FMB_OK);
    double sc = 0;
    for (int i = 0; i < ny; i++)
      sc = fmax(sc, fabs(ref[ny + i]));
    for (int p = 1; p < 6; p++) {
      CHECK(fmb_forward(m, d[p], 0, s, x, &err) == FMB_OK);
      for (int i = 0; i < ny; i++)
        worst[p] = fmax(worst[p], fabs(x[ny + i] - ref[ny + i]) / sc);
    }
    /* same Z and z̄ from both assemblies */
    const double *Z0 = fmb_data_Z(d[0]), *Z1 = fmb_data_Z(d[1]);
    const double *z0 = fmb_data_zbar(d[0]), *z1 = fmb_data_zbar(d[1]);
    double zs = 0, bs = 0;
    for (int i = 0; i < ny * ny; i++)
      zs = fmax(zs, fabs(Z0[i]));
    for (int i = 0; i < ny; i++)
      bs = fmax(bs, fabs(z0[i]));
    for (int i = 0; i < ny * ny; i++)
      zworst = fmax(zworst, fabs(Z0[i] - Z1[i]) / zs);
    for (int i = 0; i < ny; i++)
      zworst = fmax(zworst, fabs(z0[i] - z1[i]) / bs);
  }
  fprintf(stderr,
          "%s: vs reference: composite+gauss %.1e, composite+cholesky %.1e, composite+tree "
          "%.1e, jourdain+tree %.1e, articulated %.1e; Z, z̄ %.1e\n",
          rel, worst[1], worst[2], worst[3], worst[4], worst[5], zworst);
  for (int p = 1; p < 6; p++)
    CHECK(worst[p] < 1e-10);
  CHECK(zworst < 1e-12);
  for (int p = 0; p < 6; p++)
    fmb_data_free(d[p]);
  free(s), free(ref), free(x), free(tau);
  fmb_model_free(m);
}

/* the tree solver on a matrix with tree sparsity against Gauss */
static void test_tree_solver(void) {
  /* coordinate tree: 0 <- 1 <- 2, 0 <- 3 <- 4, 3 <- 5 */
  int lambda[6] = {-1, 0, 1, 0, 3, 3};
  double A[36] = {0};
  for (int i = 0; i < 6; i++) {
    A[i * 6 + i] = 10 + i;
    for (int j = lambda[i]; j >= 0; j = lambda[j])
      A[i * 6 + j] = A[j * 6 + i] = 1.0 + 0.5 * tm_rand();
  }
  double b[6] = {1, -2, 3, 0.5, -1, 2}, xt[6], xg[6], w[2 * 36 + 12];
  int iw[12], it;
  CHECK(fmb_solve_tree(6, lambda, A, b, xt, w) == FMB_OK);
  CHECK(fmb_solve_gauss(6, A, b, xg, 1e-15, 10, w, iw, &it) == FMB_OK);
  for (int i = 0; i < 6; i++)
    CHECK_NEAR(xt[i], xg[i], 1e-14);
  A[0] = -100; /* not positive definite */
  CHECK(fmb_solve_tree(6, lambda, A, b, xt, w) == FMB_ERR_NUMERIC);
}

/* The benchmarks' generated chain (fmb_model_spec_chain, fmb_modal_chain_link), rigid and
 * flexible, on every path */
static void check_chain(int flexible) {
  fmb_modal *md = flexible ? fmb_modal_chain_link(2) : NULL;
  CHECK(!flexible || md);
  fmb_model_spec *sp = fmb_model_spec_chain(7, md);
  CHECK(sp && sp->n_bodies == 8 && !strcmp(sp->hinges[7].parent, "B7"));
  fmb_error err;
  fmb_model *m = sp ? fmb_model_compile(sp, &err) : NULL;
  fmb_model_spec_free(sp);
  fmb_modal_free(md);
  CHECK(m != NULL);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
    return;
  }
  CHECK(fmb_model_ny(m) == 6 + 7 + (flexible ? 7 * 2 : 0));
  check_compiled(m, flexible ? "generated flexible chain" : "generated rigid chain");
}

int main(void) {
  RUN_CASE(test_tree_solver());
  RUN_CASE(check_chain(0));
  RUN_CASE(check_chain(1));
  const char *models[] = {
      "models/pre_impact_rigid.yaml",         "models/post_impact_rigid.yaml",
      "models/pre_impact_flex.yaml",          "models/post_impact_flex.yaml",
      "models/post_impact_flex_table3.yaml",  "models/post_impact_flex_5modes.yaml",
      "models/post_impact_flex_10modes.yaml", "models/capture_scene.yaml"};
  for (size_t k = 0; k < sizeof models / sizeof *models; k++)
    RUN_CASE(check_model(models[k]));
  RUN_CASE(check_synthetic());
  TEST_MAIN_END();
}
