/* The quaternion attitude of a free hinge (conventions §3, a project extension): every
 * computational path agrees with the reference path on quaternion models; the quaternion
 * model computes the same physics as the Euler one at the same state (the accelerations of
 * every coordinate but the attitude's, and the energies); over a few seconds the two forms
 * agree to the integrator's accuracy, their difference shrinking at order 4; a tumbling body
 * passes through beta = pi/2, where the Euler form stops, conserving momentum and energy;
 * E_kin = 1/2 ẏ^T Z ẏ with Z in the rate coordinates. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "run/columns.h"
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
  w[0] = 3.0, w[4] = -2.0;
  return 0;
}

/* the spec of a shipped model with every free hinge in the given attitude */
static fmb_model *load_as(const char *rel, fmb_attitude att) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", FLEXMB_SOURCE_DIR, rel);
  fmb_error err;
  fmb_model_spec *sp = fmb_model_spec_load(path, &err);
  CHECK(sp != NULL);
  if (!sp)
    return NULL;
  for (int h = 0; h < sp->n_hinges; h++)
    if (sp->hinges[h].type == FMB_HINGE_FREE)
      sp->hinges[h].attitude = att;
  fmb_model *m = fmb_model_compile(sp, &err);
  CHECK(m != NULL);
  fmb_model_spec_free(sp);
  return m;
}

/* a random state in the paper's form (angles away from beta = pi/2), made the model's */
static void random_state(const fmb_model *m, double *ye, double *state) {
  int ny = fmb_model_ny(m);
  for (int i = 0; i < 2 * ny; i++)
    ye[i] = tm_rand();
  fmb_state_from_euler_form(m, ye, ye + ny, state);
}

/* 1. paths on a quaternion model, and the same physics as the Euler model */
static void check_paths(fmb_model *mq, fmb_model *me, const char *rel) {
  int ny = fmb_model_ny(mq), nq = fmb_model_nq(mq), nfree = 0;
  for (int j = 0; j < fmb_model_nhinge(mq); j++)
    nfree += fmb_model_hinge_type(mq, j) == FMB_HINGE_FREE;
  CHECK(ny == fmb_model_ny(me) && nq == ny + nfree && fmb_model_nstate(mq) == nq + ny + 2);
  fmb_assembly_kind as[6] = {FMB_ASSEMBLY_JOURDAIN,  FMB_ASSEMBLY_COMPOSITE,
                             FMB_ASSEMBLY_COMPOSITE, FMB_ASSEMBLY_COMPOSITE,
                             FMB_ASSEMBLY_JOURDAIN,  FMB_ASSEMBLY_ARTICULATED};
  fmb_solver_kind so[6] = {FMB_SOLVER_GAUSS, FMB_SOLVER_GAUSS, FMB_SOLVER_CHOLESKY,
                           FMB_SOLVER_TREE,  FMB_SOLVER_TREE,  FMB_SOLVER_GAUSS};
  double *tau = calloc((size_t)ny, 8);
  tin ti = {tau, ny};
  fmb_data *d[6], *de = fmb_data_create(me, NULL, NULL);
  for (int p = 0; p < 6; p++) {
    fmb_options o;
    fmb_options_default(&o);
    o.assembly = as[p], o.solver = so[p];
    d[p] = fmb_data_create(mq, &o, NULL);
    fmb_data_set_input(d[p], inputs, &ti);
  }
  fmb_data_set_input(de, inputs, &ti);
  int nse = fmb_model_nstate(me), nsq = fmb_model_nstate(mq);
  double *ye = calloc((size_t)nse, 8), *sq = calloc((size_t)nsq, 8), *ref = calloc((size_t)nsq, 8);
  double *x = calloc((size_t)nsq, 8), *dse = calloc((size_t)nse, 8);
  double worst = 0, phys = 0, ework = 0;
  for (int tr = 0; tr < 10; tr++) {
    random_state(mq, ye, sq);
    for (int i = 0; i < ny; i++)
      tau[i] = 5 * tm_rand();
    fmb_error err;
    CHECK(fmb_forward(mq, d[0], 0, sq, ref, &err) == FMB_OK);
    double sc = 0;
    for (int i = 0; i < ny; i++)
      sc = fmax(sc, fabs(ref[nq + i]));
    for (int p = 1; p < 6; p++) {
      CHECK(fmb_forward(mq, d[p], 0, sq, x, &err) == FMB_OK);
      for (int i = 0; i < ny; i++)
        worst = fmax(worst, fabs(x[nq + i] - ref[nq + i]) / sc);
    }
    /* the Euler model at the same state: the same accelerations of every coordinate that is
     * not an attitude (the attitude's are omega-dot against Euler-angle accelerations) */
    CHECK(fmb_forward(me, de, 0, ye, dse, &err) == FMB_OK);
    for (int i = 0; i < ny; i++)
      if (fmb_model_coord_qidx(mq, i) >= 0)
        phys = fmax(phys, fabs(dse[ny + i] - ref[nq + i]) / sc);
    fmb_outputs oe, oq;
    memcpy(fmb_data_state(de), ye, sizeof(double) * (size_t)nse);
    memcpy(fmb_data_state(d[0]), sq, sizeof(double) * (size_t)nsq);
    CHECK(fmb_outputs_eval(me, de, &oe, &err) == FMB_OK);
    CHECK(fmb_outputs_eval(mq, d[0], &oq, &err) == FMB_OK);
    ework = fmax(ework, fabs(oe.energy_kinetic - oq.energy_kinetic) / oe.energy_kinetic);
    for (int k = 0; k < 3; k++)
      ework = fmax(ework, fabs(oe.angmom[k] - oq.angmom[k]) / oe.angmom_scale);
    /* Lagrange: E_kin = 1/2 ẏ^T Z ẏ, Z in the rate coordinates, symmetric */
    CHECK(fmb_mass_matrix_eval(mq, d[1], 0, sq, &err) == FMB_OK);
    const double *Z = fmb_data_Z(d[1]), *v = sq + nq;
    double ek = 0, asym = 0, zs = 0;
    for (int i = 0; i < ny; i++)
      for (int k = 0; k < ny; k++) {
        ek += 0.5 * v[i] * Z[i * ny + k] * v[k];
        asym = fmax(asym, fabs(Z[i * ny + k] - Z[k * ny + i]));
        zs = fmax(zs, fabs(Z[i * ny + k]));
      }
    CHECK(fabs(ek - oq.energy_kinetic) < 1e-11 * oq.energy_kinetic);
    CHECK(asym < 1e-12 * zs);
  }
  fprintf(stderr,
          "%s, quaternion: paths vs reference %.1e; vs the Euler model: accelerations %.1e, "
          "energy and angular momentum %.1e\n",
          rel, worst, phys, ework);
  CHECK(worst < 1e-10);
  CHECK(phys < 1e-10);
  CHECK(ework < 1e-12);
  for (int p = 0; p < 6; p++)
    fmb_data_free(d[p]);
  fmb_data_free(de);
  free(ye), free(sq), free(ref), free(x), free(dse), free(tau);
  fmb_model_free(mq);
  fmb_model_free(me);
}

static void test_paths(const char *rel) {
  fmb_model *mq = load_as(rel, FMB_ATTITUDE_QUATERNION), *me = load_as(rel, FMB_ATTITUDE_EULER);
  if (mq && me)
    check_paths(mq, me, rel);
}

/* a flexible body on a quaternion free hinge (its modes follow the quaternion's 7 positions)
 * carrying a rigid link */
static void test_flexible_free(void) {
  fmb_modal *md = fmb_modal_alloc(20, 3);
  for (int k = 0; k < 20; k++) {
    md->node_mass[k] = 0.5 + 0.3 * tm_rand();
    for (int c = 0; c < 3; c++)
      md->node_pos[3 * k + c] = tm_rand();
    for (int c = 0; c < 9; c++)
      md->phi[(size_t)k * 9 + c] = 0.2 * tm_rand();
  }
  for (int i = 0; i < 3; i++)
    md->freq_hz[i] = 1 + i, md->zeta[i] = 0.01;
  fmb_body_spec b[2];
  fmb_hinge_spec h[2];
  memset(b, 0, sizeof b);
  memset(h, 0, sizeof h);
  strcpy(b[0].name, "B1"), strcpy(b[1].name, "B2");
  b[0].modal = md;
  b[1].mass = 4, b[1].inertia[0] = 1, b[1].inertia[4] = 1.5, b[1].inertia[8] = 2;
  b[1].com[1] = 0.3;
  strcpy(h[0].name, "H1"), strcpy(h[0].parent, "B0"), strcpy(h[0].child, "B1");
  strcpy(h[1].name, "H2"), strcpy(h[1].parent, "B0"), strcpy(h[1].child, "B2");
  h[0].type = FMB_HINGE_FREE;
  h[1].type = FMB_HINGE_FREE;
  for (int j = 0; j < 2; j++) {
    h[j].D0[0] = h[j].D0[4] = h[j].D0[8] = 1;
    for (int k = 0; k < 6; k++)
      snprintf(h[j].coord[k], sizeof h[j].coord[k], "c%d_%d", j + 1, k);
  }
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "synthetic");
  sp.n_bodies = sp.n_hinges = 2, sp.bodies = b, sp.hinges = h;
  fmb_error err;
  fmb_model *me = fmb_model_compile(&sp, &err);
  h[0].attitude = h[1].attitude = FMB_ATTITUDE_QUATERNION;
  fmb_model *mq = fmb_model_compile(&sp, &err);
  CHECK(me && mq && fmb_model_nq(mq) == fmb_model_ny(mq) + 2);
  CHECK(mq && fmb_model_hinge_qoff(mq, 1) == 10 && fmb_model_hinge_yoff(mq, 1) == 9);
  if (me && mq)
    check_paths(mq, me, "synthetic (a flexible body on a quaternion hinge)");
  fmb_modal_free(md);
}

/* the base pose and energy after T s with RK4 at step h from the paper-form state ye */
static void run_pose(const fmb_model *m, const double *ye, double h, double T, double pose[13]) {
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  fmb_state_from_euler_form(m, ye, ye + fmb_model_ny(m), fmb_data_state(d));
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_RK4, fmb_model_nstate(m));
  fmb_error err;
  long n = lround(T / h);
  for (long k = 0; k < n; k++)
    CHECK(fmb_step(m, d, st, h, &err) == FMB_OK);
  fmb_outputs o;
  CHECK(fmb_outputs_eval(m, d, &o, &err) == FMB_OK);
  double r[3], A[9];
  fmb_data_body_pose(d, 0, r, A);
  memcpy(pose, r, sizeof r);
  memcpy(pose + 3, A, sizeof A);
  pose[12] = o.energy_kinetic + o.energy_elastic;
  fmb_stepper_free(st);
  fmb_data_free(d);
}

/* 2. Euler and quaternion forms from one initial state: their difference is the integrators'
 * error, shrinking at order 4 */
static void test_agreement(const char *rel, double h0) {
  fmb_model *mq = load_as(rel, FMB_ATTITUDE_QUATERNION), *me = load_as(rel, FMB_ATTITUDE_EULER);
  if (!mq || !me)
    return;
  int ny = fmb_model_ny(me);
  double *ye = calloc((size_t)(2 * ny), 8);
  tm_rng = 3; /* a fixed state (seeds 1 to 6 give ratios 14.2 to 18.4 on both models) */
  for (int i = 0; i < ny; i++)
    ye[i] = 0.3 * tm_rand(), ye[ny + i] = 0.3 * tm_rand();
  double diff[2], T = 3.0, h[2] = {h0, h0 / 2};
  for (int k = 0; k < 2; k++) {
    double pe[13], pq[13];
    run_pose(me, ye, h[k], T, pe);
    run_pose(mq, ye, h[k], T, pq);
    diff[k] = 0;
    for (int i = 0; i < 12; i++)
      diff[k] = fmax(diff[k], fabs(pe[i] - pq[i]));
    diff[k] = fmax(diff[k], fabs(pe[12] - pq[12]) / fabs(pe[12]));
  }
  fprintf(stderr,
          "%s, euler vs quaternion over %g s: %.2e at h = %g, %.2e at h = %g (ratio %.1f)\n", rel,
          T, diff[0], h[0], diff[1], h[1], diff[0] / diff[1]);
  CHECK(diff[1] < 1e-7);
  CHECK(diff[0] / diff[1] > 12 && diff[0] / diff[1] < 22); /* order 4: 16 */
  free(ye);
  fmb_model_free(mq);
  fmb_model_free(me);
}

/* 3. a free rigid body tumbling through beta = pi/2 */
static void test_tumble(void) {
  fmb_body_spec b;
  fmb_hinge_spec h;
  memset(&b, 0, sizeof b);
  memset(&h, 0, sizeof h);
  strcpy(b.name, "B1");
  b.mass = 100, b.inertia[0] = 10, b.inertia[4] = 20, b.inertia[8] = 30;
  strcpy(h.name, "H1"), strcpy(h.parent, "B0"), strcpy(h.child, "B1");
  h.type = FMB_HINGE_FREE, h.D0[0] = h.D0[4] = h.D0[8] = 1;
  const char *cn[6] = {"x1", "y1", "z1", "alpha1", "beta1", "gamma1"};
  for (int k = 0; k < 6; k++)
    strcpy(h.coord[k], cn[k]);
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "tumble");
  sp.n_bodies = sp.n_hinges = 1, sp.bodies = &b, sp.hinges = &h;
  fmb_error err;
  for (int att = 0; att < 2; att++) {
    h.attitude = att ? FMB_ATTITUDE_QUATERNION : FMB_ATTITUDE_EULER;
    fmb_model *m = fmb_model_compile(&sp, &err);
    CHECK(m != NULL);
    if (!m)
      return;
    fmb_data *d = fmb_data_create(m, NULL, NULL);
    double ye[12] = {0, 0, 0, 0.05, 0.2, 0, 0.1, -0.2, 0.05, 0.02, 1.0, 0.01};
    fmb_state_from_euler_form(m, ye, ye + 6, fmb_data_state(d));
    fmb_stepper *st = fmb_stepper_create(FMB_METHOD_RK4, fmb_model_nstate(m));
    fmb_outputs o0, o;
    CHECK(fmb_outputs_eval(m, d, &o0, &err) == FMB_OK);
    fmb_status s = FMB_OK;
    double bmax = 0;
    for (int k = 0; k < 5000 && s == FMB_OK; k++) { /* 5 s: beta passes pi/2 */
      s = fmb_step(m, d, st, 1e-3, &err);
      double r[3], A[9];
      fmb_outputs_eval(m, d, &o, NULL);
      fmb_data_body_pose(d, 0, r, A);
      bmax = fmax(bmax, fabs(A[2])); /* sin beta */
    }
    if (!att) {
      CHECK(s == FMB_ERR_NUMERIC); /* the Euler form stops at the singularity */
      CHECK(strstr(err.msg, "Euler-angle singularity") != NULL);
    } else {
      CHECK(s == FMB_OK);
      CHECK(fmb_outputs_eval(m, d, &o, &err) == FMB_OK);
      double dl = 0, dp = 0;
      for (int k = 0; k < 3; k++) {
        dl = fmax(dl, fabs(o.angmom[k] - o0.angmom[k]) / o0.angmom_scale);
        dp = fmax(dp, fabs(o.momentum[k] - o0.momentum[k]) / o0.momentum_scale);
      }
      double de = fabs(o.energy_kinetic - o0.energy_kinetic) / o0.energy_kinetic;
      fprintf(stderr,
              "tumble (quaternion): max |sin beta| %.9f; drift: momentum %.1e, angular "
              "momentum %.1e, energy %.1e; |q| - 1 before normalization %.1e\n",
              bmax, dp, dl, de, fmb_data_quat_drift(d));
      CHECK(bmax > 1 - 1e-5); /* it went through beta = pi/2 */
      CHECK(dp < 1e-12 && dl < 1e-9 && de < 1e-9);
      CHECK(fmb_data_quat_drift(d) > 0 && fmb_data_quat_drift(d) < 1e-9);
    }
    fmb_stepper_free(st);
    fmb_data_free(d);
    fmb_model_free(m);
  }
}

/* 4. the columns of a quaternion model: each name resolves to the column it was listed as
 * (x1 ... alpha1 beta1 gamma1 quat1_w ... omega1_x ...), the Euler ones computed from the
 * quaternion, restart names = state names */
static void test_columns(void) {
  fmb_model *m = load_as("models/capture_scene.yaml", FMB_ATTITUDE_QUATERNION);
  if (!m)
    return;
  int n = fmbi_column_enumerate(m, NULL, NULL, NULL, 0);
  char(*names)[FMB_NAME_MAX] = calloc((size_t)n, sizeof *names);
  int *kinds = calloc((size_t)n, sizeof(int)), *idxs = calloc((size_t)n, sizeof(int));
  fmbi_column_enumerate(m, names, kinds, idxs, n);
  int neul = 0, nstate = 0;
  for (int c = 0; c < n; c++) {
    int k, i;
    CHECK(fmbi_column_resolve(m, names[c], &k, &i) && k == kinds[c] && i == idxs[c]);
    neul += k == FMB_COL_EULER;
    nstate += fmb_model_find_state(m, names[c]) >= 0;
  }
  CHECK(neul == 6);                     /* alpha/beta/gamma of H1 and of HT */
  CHECK(nstate == fmb_model_nstate(m)); /* every state entry is a column */
  CHECK(fmb_model_find_state(m, "quatHT_w") >= 0 && fmb_model_find_state(m, "omega1_z") >= 0);
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  double *ye = calloc((size_t)fmb_model_nstate(m), 8);
  random_state(m, ye, fmb_data_state(d));
  fmb_outputs o;
  fmb_error err;
  CHECK(fmb_outputs_eval(m, d, &o, &err) == FMB_OK);
  for (int c = 0; c < n; c++)
    if (kinds[c] == FMB_COL_EULER) { /* the angles the state was made from */
      int iy = fmb_model_find_coord(m, names[c]);
      CHECK_NEAR(fmbi_column_value(m, d, &o, kinds[c], idxs[c]), ye[iy], 1e-12);
    }
  free(ye), free(names), free(kinds), free(idxs);
  fmb_data_free(d);
  fmb_model_free(m);
}

int main(void) {
  RUN_CASE(test_columns());
  RUN_CASE(test_paths("models/pre_impact_flex.yaml"));
  RUN_CASE(test_paths("models/capture_scene.yaml"));
  RUN_CASE(test_flexible_free());
  RUN_CASE(test_agreement("models/pre_impact_rigid.yaml", 0.02));
  /* the wings' modes need smaller steps to reach the asymptotic regime */
  RUN_CASE(test_agreement("models/pre_impact_flex.yaml", 0.005));
  RUN_CASE(test_tumble());
  TEST_MAIN_END();
}
