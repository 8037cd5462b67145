/* Viscous joint damping (src/engine/forward.c, hinge_forces): the generalized force
 * tau_d = -c q̇ on each 1-DOF hinge's coordinate.
 *   - every computational path (Jourdain + Gauss, composite, Cholesky, tree, articulated)
 *     gives the same accelerations with damping, to 1e-10 relative;
 *   - by Lagrange / d'Alembert the damping is exactly a generalized force -c q̇: a damped
 *     model gives the accelerations of the undamped one driven by the input -c q̇, and its
 *     dissipated power is c q̇^2, while the inputs' power and fmb_data_applied_forces stay
 *     the inputs' alone;
 *   - a prescribed coordinate's damping goes into its constraint force (lambda grows by
 *     c q̇), the free coordinates do not feel it, and dE/dt = P_in - P_damp is unchanged;
 *   - a damped free-floating chain with no input: E_kin + W_damp constant to the
 *     integrator's error (falling as dt^4), E_kin decreasing, p and L conserved (the
 *     damping is internal). */
#include <math.h>
#include <string.h>

#include "testmodels.h"
#include "testutil.h"

typedef struct {
  const double *tau; /* [ny] base inputs */
  const double *c;   /* [ny] NULL, or -c q̇ is added to the inputs (the undamped twin) */
  int ny, nq;
} tin;

static int inputs(double t, const double *s, double *tau, double *w, void *u) {
  (void)t, (void)w;
  const tin *ti = u;
  for (int i = 0; i < ti->ny; i++)
    tau[i] = (ti->tau ? ti->tau[i] : 0.0) + (ti->c ? -ti->c[i] * s[ti->nq + i] : 0.0);
  return 0;
}

/* The model of rel compiled with damping c_j = c0 (1 + j/4) on every revolute hinge j, or
 * only on the hinge of coordinate only (c0 = 0: the undamped twin); cy[ny] (may be NULL)
 * gets each coordinate's c. */
static fmb_model *damped(const char *rel, double c0, const char *only, double *cy) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", FLEXMB_SOURCE_DIR, rel);
  fmb_error err;
  fmb_model_spec *sp = fmb_model_spec_load(path, &err);
  CHECK(sp != NULL);
  if (!sp)
    return NULL;
  for (int j = 0; j < sp->n_hinges; j++)
    if (sp->hinges[j].type == FMB_HINGE_REVOLUTE &&
        (!only || !strcmp(sp->hinges[j].coord[0], only)))
      sp->hinges[j].damping = c0 * (1.0 + 0.25 * j);
  fmb_model *m = fmb_model_compile(sp, &err);
  fmb_model_spec_free(sp);
  CHECK(m != NULL);
  if (m && cy) {
    memset(cy, 0, sizeof(double) * (size_t)fmb_model_ny(m));
    for (int j = 0; j < fmb_model_nbody(m); j++)
      if (fmb_model_hinge_type(m, j) != FMB_HINGE_FREE)
        cy[fmb_model_hinge_yoff(m, j)] = fmb_model_hinge_damping(m, j);
  }
  return m;
}

static fmb_data *data_on(const fmb_model *m, fmb_assembly_kind a, fmb_solver_kind s, tin *ti) {
  fmb_options o;
  fmb_options_default(&o);
  o.assembly = a, o.solver = s;
  fmb_data *d = fmb_data_create(m, &o, NULL);
  fmb_data_set_input(d, inputs, ti);
  return d;
}

/* (a) all paths agree with damping, and damping = the input -c q̇ on an undamped twin. */
static void test_paths(const char *rel) {
  double cy[64];
  fmb_model *m = damped(rel, 3.0, NULL, cy), *m0 = damped(rel, 0.0, NULL, NULL);
  if (!m || !m0)
    return;
  int ny = fmb_model_ny(m), nq = fmb_model_nq(m);
  double tau[64], s[160], ref[160], x[160], x0[160];
  tin ti = {tau, NULL, ny, nq}, ti0 = {tau, cy, ny, nq};
  struct {
    fmb_assembly_kind a;
    fmb_solver_kind s;
  } paths[6] = {
      {FMB_ASSEMBLY_JOURDAIN, FMB_SOLVER_GAUSS},     {FMB_ASSEMBLY_COMPOSITE, FMB_SOLVER_GAUSS},
      {FMB_ASSEMBLY_COMPOSITE, FMB_SOLVER_CHOLESKY}, {FMB_ASSEMBLY_COMPOSITE, FMB_SOLVER_TREE},
      {FMB_ASSEMBLY_JOURDAIN, FMB_SOLVER_TREE},      {FMB_ASSEMBLY_ARTICULATED, FMB_SOLVER_GAUSS}};
  fmb_data *d[6], *d0[6];
  for (int p = 0; p < 6; p++) {
    d[p] = data_on(m, paths[p].a, paths[p].s, &ti);
    d0[p] = data_on(m0, paths[p].a, paths[p].s, &ti0);
  }
  double worst = 0, twin = 0, dpow = 0;
  fmb_error err;
  for (int tr = 0; tr < 8; tr++) {
    tm_random_state(m, s, 1.0, 1.0);
    for (int i = 0; i < ny; i++)
      tau[i] = 5 * tm_rand();
    CHECK(fmb_forward(m, d[0], 0, s, ref, &err) == FMB_OK);
    double sc = 0, pd = 0, pin = 0;
    for (int i = 0; i < ny; i++) {
      sc = fmax(sc, fabs(ref[nq + i]));
      pd += cy[i] * s[nq + i] * s[nq + i];
      pin += tau[i] * s[nq + i] * (cy[i] != 0); /* inputs act on hinge coordinates only */
    }
    for (int p = 0; p < 6; p++) {
      CHECK(fmb_forward(m, d[p], 0, s, x, &err) == FMB_OK);
      for (int i = 0; i < ny; i++)
        worst = fmax(worst, fabs(x[nq + i] - ref[nq + i]) / sc);
      /* the applied forces are the inputs only; the damping's power is c q̇^2 */
      CHECK(!memcmp(fmb_data_applied_forces(d[p]), tau, sizeof(double) * (size_t)ny));
      dpow = fmax(dpow, fabs(x[nq + ny + 1] - pd) / pd);
      dpow = fmax(dpow, fabs(x[nq + ny] - pin) / fmax(fabs(pin), 1.0));
      CHECK(fmb_forward(m0, d0[p], 0, s, x0, &err) == FMB_OK);
      for (int i = 0; i < ny; i++)
        twin = fmax(twin, fabs(x0[nq + i] - x[nq + i]) / sc);
    }
    /* without the twin's -c q̇ input the joints' accelerations differ: damping acts */
    ti0.c = NULL;
    CHECK(fmb_forward(m0, d0[0], 0, s, x0, &err) == FMB_OK);
    double diff = 0, jsc = 0;
    for (int i = 0; i < ny; i++)
      if (cy[i] != 0) {
        diff = fmax(diff, fabs(x0[nq + i] - ref[nq + i]));
        jsc = fmax(jsc, fabs(ref[nq + i]));
      }
    CHECK(diff > 1e-3 * jsc);
    ti0.c = cy;
  }
  fprintf(stderr,
          "%s damped: paths agree to %.2e, damped vs undamped + input -c qd %.2e, damping "
          "power / c qd^2 and input power %.2e\n",
          rel, worst, twin, dpow);
  CHECK(worst < 1e-10);
  CHECK(twin < 1e-12);
  CHECK(dpow < 1e-13);
  for (int p = 0; p < 6; p++)
    fmb_data_free(d[p]), fmb_data_free(d0[p]);
  fmb_model_free(m);
  fmb_model_free(m0);
}

typedef struct {
  double acc;
  int iy;
} presc;
static int prescribe(double t, const double *s, double *ydd, void *u) {
  (void)t, (void)s;
  const presc *p = u;
  ydd[p->iy] = p->acc;
  return 0;
}

/* A prescribed coordinate's damping goes into its constraint force. */
static void test_prescribed(const char *rel) {
  double cy[64];
  fmb_model *m = damped(rel, 4.0, "theta3", cy), *m0 = damped(rel, 0.0, NULL, NULL);
  if (!m || !m0)
    return;
  int ny = fmb_model_ny(m), nq = fmb_model_nq(m), iy = fmb_model_find_coord(m, "theta3");
  CHECK(iy >= 0 && cy[iy] > 0);
  double tau[64], s[160], x[160], x0[160], c = cy[iy];
  tin ti = {tau, NULL, ny, nq};
  presc pr = {0.7, iy};
  fmb_data *d = data_on(m, FMB_ASSEMBLY_COMPOSITE, FMB_SOLVER_GAUSS, &ti);
  fmb_data *d0 = data_on(m0, FMB_ASSEMBLY_COMPOSITE, FMB_SOLVER_GAUSS, &ti);
  fmb_data *dd[2] = {d, d0};
  for (int k = 0; k < 2; k++) {
    fmb_data_set_prescribed(dd[k], iy, 1);
    fmb_data_set_prescribe_fn(dd[k], prescribe, &pr);
  }
  fmb_error err;
  tm_random_state(m, s, 1.0, 1.0);
  for (int i = 0; i < ny; i++)
    tau[i] = 5 * tm_rand();
  CHECK(fmb_forward(m, d, 0, s, x, &err) == FMB_OK);
  CHECK(fmb_forward(m0, d0, 0, s, x0, &err) == FMB_OK);
  double worst = 0, sc = 0;
  for (int i = 0; i < ny; i++)
    sc = fmax(sc, fabs(x0[nq + i]));
  for (int i = 0; i < ny; i++)
    worst = fmax(worst, fabs(x[nq + i] - x0[nq + i]) / sc);
  double qd = s[nq + iy], lam = fmb_data_constraint_forces(d)[iy],
         lam0 = fmb_data_constraint_forces(d0)[iy];
  /* dE/dt = P_in - P_damp: the same motion, the same rate of change of the energy */
  double pbal = (x[nq + ny] - x[nq + ny + 1]) - (x0[nq + ny] - x0[nq + ny + 1]);
  fprintf(stderr,
          "%s prescribed theta3 damped: free accelerations differ by %.2e, lambda - lambda0 - "
          "c qd = %.2e, dE/dt difference %.2e\n",
          rel, worst, lam - lam0 - c * qd, pbal);
  CHECK(x[nq + iy] == 0.7);
  CHECK(worst < 1e-12);
  CHECK_NEAR(lam - lam0, c * qd, 1e-12 * fmax(1.0, fabs(lam0)));
  CHECK_NEAR(x[nq + ny + 1], c * qd * qd, 1e-14 * fmax(1.0, c * qd * qd));
  CHECK(fabs(pbal) < 1e-10 * fmax(1.0, fabs(x0[nq + ny])));
  fmb_data_free(d);
  fmb_data_free(d0);
  fmb_model_free(m);
  fmb_model_free(m0);
}

/* Largest |E_kin + E_el + W_damp - E0| / E0 over a damped free motion; the final energy
 * fraction, the momentum drifts, whether E_kin + E_el fell at every step. */
static double free_motion(const fmb_model *m, double dt, double tf, double *efrac, double *dp,
                          double *dl, int *monotone) {
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  int ny = fmb_model_ny(m), nq = fmb_model_nq(m);
  double *s = fmb_data_state(d);
  memset(s, 0, sizeof(double) * (size_t)fmb_model_nstate(m));
  for (int i = 6; i < ny; i++) /* joint and wing rates; the base at rest */
    s[nq + i] = 0.02 * (1 + (i % 3)) * ((i % 2) ? 1 : -1);
  s[fmb_model_find_coord(m, "theta2")] = 1.5;
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  fmb_outputs o;
  fmb_error err;
  fmb_outputs_eval(m, d, &o, &err);
  double e0 = o.energy_kinetic + o.energy_elastic, prev = e0, worst = 0, p0[3], L0[3];
  memcpy(p0, o.momentum, sizeof p0);
  memcpy(L0, o.angmom, sizeof L0);
  *dp = *dl = 0, *monotone = 1;
  int n = (int)lround(tf / dt);
  for (int k = 0; k < n; k++) {
    CHECK(fmb_step(m, d, st, dt, &err) == FMB_OK);
    fmb_outputs_eval(m, d, &o, &err);
    double e = o.energy_kinetic + o.energy_elastic;
    CHECK(o.work_input == 0.0);
    worst = fmax(worst, fabs(e + o.work_damping - e0));
    *monotone &= e <= prev;
    prev = e;
    for (int r = 0; r < 3; r++) {
      *dp = fmax(*dp, fabs(o.momentum[r] - p0[r]) / o.momentum_scale);
      *dl = fmax(*dl, fabs(o.angmom[r] - L0[r]) / o.angmom_scale);
    }
  }
  *efrac = prev / e0;
  fmb_stepper_free(st);
  fmb_data_free(d);
  return worst / e0;
}

/* (b) energy: a damped free-floating chain with zero input. */
static void test_energy(const char *rel) {
  fmb_model *m = damped(rel, 20.0, NULL, NULL);
  if (!m)
    return;
  double f1, f2, dp, dl;
  int mono1, mono2;
  double e1 = free_motion(m, 0.004, 10.0, &f1, &dp, &dl, &mono1);
  double e2 = free_motion(m, 0.002, 10.0, &f2, &dp, &dl, &mono2);
  fprintf(stderr,
          "%s damped free motion: |E + W_damp - E0| / E0 = %.2e (dt 0.004), %.2e (dt 0.002), "
          "ratio %.1f; E(10 s) / E0 = %.3f; momentum drift %.2e, angular %.2e\n",
          rel, e1, e2, e1 / e2, f2, dp, dl);
  CHECK(e2 < 1e-8);
  CHECK(e1 / e2 > 12); /* fourth order: 16 */
  CHECK(mono1 && mono2);
  /* the damping took out a good part of the energy; not all of it: the momentum stays, and
   * with it the energy of the rigid motion the joints settle into */
  CHECK(f2 < 0.9);
  CHECK(dp < 1e-9 && dl < 1e-9);
  fmb_model_free(m);
}

int main(void) {
  RUN_CASE(test_paths("models/post_impact_rigid.yaml"));
  RUN_CASE(test_paths("models/post_impact_flex.yaml"));
  RUN_CASE(test_paths("models/pre_impact_flex.yaml"));
  RUN_CASE(test_prescribed("models/post_impact_flex.yaml"));
  RUN_CASE(test_energy("models/pre_impact_rigid.yaml"));
  RUN_CASE(test_energy("models/pre_impact_flex.yaml"));
  TEST_MAIN_END();
}
