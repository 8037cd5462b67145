/* Topology (src/engine/topology.c, src/compiler/model_compile.c): incidence and channel matrices of
 * the paper's systems (eq. 1-14, conventions §9), the ancestor relation, and rejected topologies.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "testmodels.h"
#include "testutil.h"
#include "util/bounds.h"

/* S_Rbt of eq. 1 (rows B0..B10, columns H1..H10) */
static void expected_S_rbt(double *S, int ncols) {
  int parent[11] = {0, 0, 1, 1, 1, 4, 5, 6, 7, 8, 9}; /* i+(j), j = 1..10 (eq. 3) */
  for (int j = 1; j <= 10; j++) {
    S[parent[j] * ncols + (j - 1)] = 1;
    S[j * ncols + (j - 1)] = -1;
  }
}

static void test_pre_impact(void) {
  fmb_model *m = tm_load("models/pre_impact_rigid.yaml");
  CHECK(m != NULL);
  if (!m)
    return;
  CHECK(fmb_model_nbody(m) == 10);
  CHECK(fmb_model_ny(m) == 15); /* 6 + 2 + 7 */
  double S[11 * 10], Se[11 * 10] = {0}, T[100];
  fmb_model_incidence(m, S);
  expected_S_rbt(Se, 10);
  int same = 1;
  for (int i = 0; i < 110; i++)
    same &= S[i] == Se[i];
  CHECK(same);
  /* eq. 5: row 1 (H1) all -1; H2 -> B2 only; H3 -> B3 only; H_j (j >= 4) on B_j..B10. */
  fmb_model_channel(m, T);
  int okT = 1;
  for (int j = 1; j <= 10; j++)
    for (int i = 1; i <= 10; i++) {
      double e = 0;
      if (j == 1)
        e = -1;
      else if (j <= 3)
        e = i == j ? -1 : 0;
      else
        e = i >= j ? -1 : 0;
      okT &= T[(j - 1) * 10 + (i - 1)] == e;
    }
  CHECK(okT);
  /* B_k < B_j relation */
  CHECK(fmb_model_is_ancestor(m, 0, 9));  /* B1 < B10 */
  CHECK(fmb_model_is_ancestor(m, 3, 9));  /* B4 < B10 */
  CHECK(!fmb_model_is_ancestor(m, 1, 9)); /* B2 not < B10 */
  CHECK(!fmb_model_is_ancestor(m, 9, 9));
  fmb_model_free(m);
}

static void test_post_impact(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  CHECK(m != NULL);
  if (!m)
    return;
  CHECK(fmb_model_nbody(m) == 12); /* B'10 welded into B^10 */
  CHECK(fmb_model_ny(m) == 17);
  CHECK(strcmp(fmb_model_hinge_name(m, 10), "H11") == 0);
  CHECK(strcmp(fmb_model_hinge_name(m, 11), "H12") == 0);
  double S[13 * 12], Se[13 * 12] = {0}, T[144];
  fmb_model_incidence(m, S);
  expected_S_rbt(Se, 12);
  /* eq. 8 corrected (conventions §9): the B^10 row of S_12 is [1, 1]; S_22 = -E (eq. 10) */
  Se[10 * 12 + 10] = 1;
  Se[10 * 12 + 11] = 1;
  Se[11 * 12 + 10] = -1;
  Se[12 * 12 + 11] = -1;
  int same = 1;
  for (int i = 0; i < 13 * 12; i++)
    same &= S[i] == Se[i];
  CHECK(same);
  fmb_model_channel(m, T);
  /* eq. 11-14 corrected: T_Rbt block as eq. 5; T_12 columns (H1..H10 for B11, B12) are
   * [-1 0 0 -1 ... -1]; T_21 = 0; T_22 = -E. */
  int okT = 1;
  for (int j = 1; j <= 12; j++)
    for (int i = 1; i <= 12; i++) {
      double e;
      if (j == 1)
        e = -1;
      else if (j <= 3)
        e = i == j ? -1 : 0;
      else if (j <= 10)
        e = (i >= j) ? -1 : 0; /* includes B11, B12 (> 10) */
      else
        e = i == j ? -1 : 0;
      okT &= T[(j - 1) * 12 + (i - 1)] == e;
    }
  CHECK(okT);
  CHECK(fmb_model_is_ancestor(m, 9, 10));   /* B^10 < B11 */
  CHECK(!fmb_model_is_ancestor(m, 10, 11)); /* B11 not < B12: both hang on B^10 */
  /* composite B^10 = B10 + B'10 */
  CHECK_NEAR(fmb_model_body_mass(m, 9), 5030.0, 1e-9);
  fmb_model_free(m);
}

/* A small spec: B1 free, B2 on B1, B3 on B2. */
static void chain(fmb_model_spec *s, fmb_body_spec *b, fmb_hinge_spec *h) {
  memset(s, 0, sizeof *s);
  memset(b, 0, 3 * sizeof *b);
  memset(h, 0, 3 * sizeof *h);
  strcpy(s->file, "chain.yaml");
  const char *bn[3] = {"B1", "B2", "B3"};
  const char *par[3] = {"B0", "B1", "B2"};
  for (int i = 0; i < 3; i++) {
    strcpy(b[i].name, bn[i]);
    b[i].mass = 1;
    b[i].inertia[0] = b[i].inertia[4] = b[i].inertia[8] = 1;
    b[i].line = 10 + i;
    snprintf(h[i].name, sizeof h[i].name, "H%d", i + 1);
    h[i].type = i == 0 ? FMB_HINGE_FREE : FMB_HINGE_REVOLUTE;
    strcpy(h[i].parent, par[i]);
    strcpy(h[i].child, bn[i]);
    h[i].D0[0] = h[i].D0[4] = h[i].D0[8] = 1;
    h[i].line = 20 + i;
    if (i == 0) {
      const char *c[6] = {"x1", "y1", "z1", "alpha1", "beta1", "gamma1"};
      for (int k = 0; k < 6; k++)
        strcpy(h[i].coord[k], c[k]);
    } else {
      snprintf(h[i].coord[0], sizeof h[i].coord[0], "q%d", i + 1);
    }
  }
  s->n_bodies = 3;
  s->n_hinges = 3;
  s->bodies = b;
  s->hinges = h;
}

static void expect_reject(fmb_model_spec *s, const char *where, const char *needle, int line) {
  fmb_error err;
  fmb_model *m = fmb_model_compile(s, &err);
  CHECK(m == NULL);
  fmb_model_free(m);
  CHECK(err.status == FMB_ERR_INPUT);
  CHECK(strcmp(err.where, where) == 0);
  CHECK(strstr(err.msg, needle) != NULL);
  CHECK(strcmp(err.file, "chain.yaml") == 0);
  CHECK(err.line == line);
  if (strcmp(err.where, where) != 0 || !strstr(err.msg, needle))
    fprintf(stderr, "  got where='%s' msg='%s'\n", err.where, err.msg);
}

static void test_rejections(void) {
  fmb_model_spec s;
  fmb_body_spec b[3];
  fmb_hinge_spec h[3];
  fmb_error err;
  chain(&s, b, h);
  fmb_model *m = fmb_model_compile(&s, &err);
  CHECK(m != NULL);
  fmb_model_free(m);

  chain(&s, b, h); /* cycle: B2's parent is B3, B3's parent is B2 */
  strcpy(h[1].parent, "B3");
  expect_reject(&s, "H2", "cycle", 21);

  chain(&s, b, h); /* two parents */
  strcpy(h[2].parent, "B1");
  strcpy(h[2].child, "B2");
  expect_reject(&s, "H3", "two parents", 22);

  chain(&s, b, h); /* detached body: no hinge reaches B3 */
  s.n_hinges = 2;
  expect_reject(&s, "B3", "detached", 12);

  chain(&s, b, h); /* unknown parent */
  strcpy(h[2].parent, "B7");
  expect_reject(&s, "H3", "does not exist", 22);

  chain(&s, b, h); /* negative mass */
  b[1].mass = -15;
  expect_reject(&s, "B2", "mass", 11);

  chain(&s, b, h); /* non-positive-definite inertia */
  b[2].inertia[8] = -1;
  expect_reject(&s, "B3", "positive definite", 12);

  chain(&s, b, h); /* triangle inequality */
  b[2].inertia[8] = 3;
  expect_reject(&s, "B3", "triangle", 12);

  chain(&s, b, h); /* D0 not a rotation */
  h[1].D0[0] = 2;
  expect_reject(&s, "H2", "rotation", 21);

  chain(&s, b, h); /* free hinge not on B0 */
  h[1].type = FMB_HINGE_FREE;
  expect_reject(&s, "H2", "free hinge", 21);
}

/* A tree of n bodies listed children before parents (the compiler reorders it), B_i on B_p[i]
 * (p[i] < i, -1 for B0), or a chain (p[i] = i - 1) */
static void tree_spec(fmb_model_spec *s, fmb_body_spec *b, fmb_hinge_spec *h, const int *p, int n) {
  memset(s, 0, sizeof *s);
  memset(b, 0, (size_t)n * sizeof *b);
  memset(h, 0, (size_t)n * sizeof *h);
  strcpy(s->file, "tree.yaml");
  for (int k = 0; k < n; k++) {
    int i = n - 1 - k; /* entry k holds body i */
    snprintf(b[k].name, sizeof b[k].name, "B%d", i + 1);
    b[k].mass = 1;
    b[k].inertia[0] = b[k].inertia[4] = b[k].inertia[8] = 1;
    b[k].line = 10 + k;
    snprintf(h[k].name, sizeof h[k].name, "H%d", i + 1);
    h[k].type = p[i] < 0 ? FMB_HINGE_FREE : FMB_HINGE_REVOLUTE;
    snprintf(h[k].parent, sizeof h[k].parent, "B%d", p[i] + 1);
    strcpy(h[k].child, b[k].name);
    h[k].D0[0] = h[k].D0[4] = h[k].D0[8] = 1;
    h[k].line = 10 + n + k;
    for (int c = 0; c < (p[i] < 0 ? 6 : 1); c++)
      snprintf(h[k].coord[c], sizeof h[k].coord[c], "q%d_%d", i + 1, c);
  }
  s->n_bodies = s->n_hinges = n;
  s->bodies = b;
  s->hinges = h;
}

/* The ancestor relation and the channel matrix of a compiled tree against the spec's parents
 * (by name, so independently of the compiled order), and the compiler's own bound on bodies. */
static void test_large_tree(void) {
  enum { N = 400 };
  int p[N];
  fmb_model_spec s;
  fmb_body_spec *b = calloc(FMB_BOUND_BODIES + 1, sizeof *b);
  fmb_hinge_spec *h = calloc(FMB_BOUND_BODIES + 1, sizeof *h);
  int *cp = calloc(FMB_BOUND_BODIES + 1, sizeof *cp);
  double *T = calloc((size_t)N * N, sizeof *T);
  CHECK(b && h && cp && T);
  if (!b || !h || !cp || !T)
    goto done;
  srand(7);
  p[0] = -1;
  for (int i = 1; i < N; i++)
    p[i] = rand() % i;
  tree_spec(&s, b, h, p, N);
  fmb_error err;
  fmb_model *m = fmb_model_compile(&s, &err);
  CHECK(m != NULL);
  if (!m)
    goto done;
  int cb[N]; /* compiled body of B_{i+1} */
  for (int i = 0; i < N; i++) {
    char name[16];
    snprintf(name, sizeof name, "B%d", i + 1);
    cb[i] = fmb_model_find_body(m, name);
  }
  fmb_model_channel(m, T);
  int agree = 1;
  for (int j = 0; j < N; j++)
    for (int k = 0; k < N; k++) {
      int anc = 0;
      for (int q = p[j]; q >= 0 && !anc; q = p[q])
        anc = q == k;
      agree &= fmb_model_is_ancestor(m, cb[k], cb[j]) == anc;
      agree &= T[(size_t)cb[k] * N + (size_t)cb[j]] == (anc || k == j ? -1.0 : 0.0);
    }
  CHECK(agree);
  fmb_model_free(m);

  /* a chain of one body more than the bound: refused at the entry of the first beyond */
  for (int i = 0; i <= FMB_BOUND_BODIES; i++)
    cp[i] = i - 1;
  tree_spec(&s, b, h, cp, FMB_BOUND_BODIES + 1);
  m = fmb_model_compile(&s, &err);
  CHECK(m == NULL && err.status == FMB_ERR_INPUT && err.line == 10 + FMB_BOUND_BODIES &&
        !strcmp(err.where, b[FMB_BOUND_BODIES].name) &&
        strstr(err.msg, "the model has 5001 bodies: flexmb takes at most 5000 bodies"));
  fmb_model_free(m);
  /* and one at the bound is compiled */
  tree_spec(&s, b, h, cp, FMB_BOUND_BODIES);
  m = fmb_model_compile(&s, &err);
  CHECK(m != NULL && fmb_model_nbody(m) == FMB_BOUND_BODIES);
  fmb_model_free(m);
done:
  free(b);
  free(h);
  free(cp);
  free(T);
}

/* Out-of-range indices (flexmb.h): every accessor answers by its kind, for -1, n and the -1 of
 * a failed find; the data's pose and tip accessors too */
static void test_index_checks(void) {
  fmb_model *m = tm_load("models/post_impact_flex.yaml");
  CHECK(m != NULL);
  if (!m)
    return;
  int n = fmb_model_nbody(m), ny = fmb_model_ny(m);
  int bad[4] = {-1, n, fmb_model_find_body(m, "nope"), fmb_model_find_hinge(m, "nope")};
  CHECK(bad[2] == -1 && bad[3] == -1);
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  for (int k = 0; k < 4; k++) {
    int j = bad[k];
    double v3[3] = {0, 0, 0}, v9[9] = {0}, lo = 0, up = 0, p[3] = {0}, a[3] = {0};
    CHECK(fmb_model_body_name(m, j) == NULL && fmb_model_hinge_name(m, j) == NULL);
    CHECK(fmb_model_body_nmodes(m, j) == -1 && fmb_model_body_nnodes(m, j) == -1);
    CHECK(fmb_model_body_node_pos(m, j) == NULL && fmb_model_body_node_phi(m, j) == NULL);
    CHECK(fmb_model_hinge_yoff(m, j) == -1 && fmb_model_hinge_ny(m, j) == -1);
    CHECK(fmb_model_hinge_qoff(m, j) == -1 && fmb_model_hinge_nqpos(m, j) == -1);
    CHECK(fmb_model_hinge_parent(m, j) == FMB_BAD_INDEX);
    CHECK(fmb_model_body_has_tip(m, j) == 0 && fmb_model_is_ancestor(m, j, 1) == 0 &&
          fmb_model_is_ancestor(m, 0, j) == 0);
    CHECK(fmb_model_hinge_type(m, j) == FMB_HINGE_NONE);
    CHECK(fmb_model_hinge_attitude(m, j) == FMB_ATTITUDE_NONE);
    CHECK(isnan(fmb_model_hinge_damping(m, j)) && isnan(fmb_model_hinge_effort(m, j)));
    CHECK(isnan(fmb_model_body_mass(m, j)) && isnan(fmb_model_mode_omega(m, j, 0)) &&
          isnan(fmb_model_mode_zeta(m, j, 0)));
    CHECK(fmb_model_hinge_limits(m, j, &lo, &up) == 0 && isnan(lo) && isnan(up));
    fmb_model_hinge_axis(m, j, v3);
    CHECK(isnan(v3[0]) && isnan(v3[1]) && isnan(v3[2]));
    fmb_model_body_com(m, j, v3);
    CHECK(isnan(v3[0]) && isnan(v3[2]));
    fmb_model_body_inertia(m, j, v9);
    CHECK(isnan(v9[0]) && isnan(v9[8]));
    fmb_model_hinge_frame(m, j, v9, p, a);
    CHECK(isnan(v9[0]) && isnan(v9[8]) && isnan(p[2]) && isnan(a[2]));
    fmb_model_hinge_frame(m, j, NULL, NULL, a); /* NULL outputs stay allowed */
    double pos[3] = {0}, A[9] = {0};
    fmb_data_body_pose(d, j, pos, A);
    CHECK(isnan(pos[0]) && isnan(pos[2]) && isnan(A[0]) && isnan(A[8]));
    CHECK(isnan(fmb_data_tip_deflection(m, d, j)));
    /* coordinates, states, geometry */
    CHECK(fmb_model_coord_name(m, j == n ? ny : j) == NULL);
    CHECK(fmb_model_coord_qidx(m, j == n ? ny : j) == FMB_BAD_INDEX);
    CHECK(fmb_model_state_name(m, j == n ? fmb_model_nstate(m) : j) == NULL);
    CHECK(fmb_data_is_prescribed(d, j == n ? ny : j) == 0);
    CHECK(fmb_model_geom(m, j == n ? fmb_model_ngeom(m) : j) == NULL);
    CHECK(fmb_model_geom_body(m, j == n ? fmb_model_ngeom(m) : j) == FMB_BAD_INDEX);
    CHECK(fmb_model_equiv_box_body(m, j == n ? fmb_model_nequiv_box(m) : j) == FMB_BAD_INDEX);
    /* a free hinge's state: nothing written for a hinge out of range */
    double *st = fmb_data_state(d), r0[3] = {1, 2, 3}, I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double before = st[0];
    fmb_state_set_free_hinge(m, st, j, r0, I, r0, r0, NULL);
    CHECK(st[0] == before);
  }
  /* a mode out of range of a flexible body, a hinge that is not free */
  int wing = fmb_model_find_body(m, "B2");
  CHECK(fmb_model_body_nmodes(m, wing) > 0);
  CHECK(isnan(fmb_model_mode_omega(m, wing, fmb_model_body_nmodes(m, wing))));
  CHECK(isnan(fmb_model_mode_zeta(m, wing, -1)));
  CHECK(fmb_model_mode_omega(m, wing, 0) > 0);
  double *st = fmb_data_state(d), r0[3] = {1, 2, 3}, I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  int q2 = fmb_model_hinge_qoff(m, 1);
  double before = st[q2];
  fmb_state_set_free_hinge(m, st, 1, r0, I, r0, r0, NULL); /* hinge 1 is revolute */
  CHECK(fmb_model_hinge_type(m, 1) == FMB_HINGE_REVOLUTE && st[q2] == before);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* fmb_model_find_coord is the rate index; fmb_model_find_coord_qidx the position's, which
 * differs after a quaternion hinge (7 positions, 6 rates) */
static void test_find_coord_qidx(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/post_impact_flex.yaml", FLEXMB_SOURCE_DIR);
  fmb_error err;
  for (int att = 0; att < 2; att++) {
    fmb_model_spec *sp = fmb_model_spec_load(path, &err);
    CHECK(sp != NULL);
    if (!sp)
      return;
    for (int h = 0; h < sp->n_hinges; h++)
      if (sp->hinges[h].type == FMB_HINGE_FREE)
        sp->hinges[h].attitude = att ? FMB_ATTITUDE_QUATERNION : FMB_ATTITUDE_EULER;
    fmb_model *m = fmb_model_compile(sp, &err);
    fmb_model_spec_free(sp);
    CHECK(m != NULL);
    if (!m)
      return;
    int iy = fmb_model_find_coord(m, "theta1"), iq = fmb_model_find_coord_qidx(m, "theta1");
    CHECK(iy >= 0 && iq == fmb_model_coord_qidx(m, iy));
    CHECK(iq == iy + att); /* one more position before it with a quaternion base */
    CHECK(!strcmp(fmb_model_state_name(m, iq), "theta1"));
    CHECK(fmb_model_find_coord_qidx(m, "nope") == -1);
    for (int i = 0; i < fmb_model_ny(m); i++) {
      const char *nm = fmb_model_coord_name(m, i);
      CHECK(fmb_model_find_coord_qidx(m, nm) == fmb_model_coord_qidx(m, i));
    }
    fmb_model_free(m);
  }
}

int main(void) {
  RUN_CASE(test_pre_impact());
  RUN_CASE(test_post_impact());
  RUN_CASE(test_rejections());
  RUN_CASE(test_large_tree());
  RUN_CASE(test_index_checks());
  RUN_CASE(test_find_coord_qidx());
  TEST_MAIN_END();
}
