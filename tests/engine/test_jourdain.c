/* Jourdain assembly (src/engine/jourdain.c with src/engine/body_inertia.c): the equations Z ÿ = z +
 * f_ey (eq. 97) are checked against Lagrange's equations built by finite differences of the kinetic
 * energy alone,  d/dt(dT/dẏ) - dT/dy = Q,  on random states of the shipped models; Z is symmetric
 * positive definite along a V2 trajectory. */
#include <math.h>
#include <string.h>

#include "engine/model_internal.h"
#include "testlagrange.h"
#include "testmodels.h"
#include "testutil.h"

static void test_lagrange(const char *model) {
  fmb_model *m = tm_load(model);
  CHECK(m != NULL);
  if (!m)
    return;
  double r = lagrange_residual(m, NULL, 4);
  fprintf(stderr, "%s: Lagrange residual (relative) %.2e\n", model, r);
  CHECK(r < 1e-6);
  fmb_model_free(m);
}

/* Z symmetric positive definite along the V2 trajectory */
static void test_Z_spd(void) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V2.yaml");
  CHECK(sc != NULL);
  if (!sc)
    return;
  const fmb_model *m = sc->model;
  int ny = m->ny;
  fmb_data *d = fmb_data_create(m, &sc->options, NULL);
  fmb_data_set_input(d, fmb_scenario_inputs, sc);
  memcpy(fmb_data_state(d), sc->state0, sizeof(double) * (size_t)m->nstate);
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, m->nstate);
  double *L = calloc((size_t)ny * ny, 8), *ds = calloc((size_t)m->nstate, 8);
  int sym = 1, spd = 1;
  fmb_error err;
  for (int k = 0; k <= 2000; k += 1) {
    if (k % 100 == 0) {
      CHECK(fmb_mass_matrix_eval(m, d, fmb_data_time(d), fmb_data_state(d), &err) == FMB_OK);
      const double *Z = fmb_data_Z(d);
      for (int i = 0; i < ny; i++)
        for (int j = 0; j < ny; j++)
          if (fabs(Z[i * ny + j] - Z[j * ny + i]) > 1e-12 * (fabs(Z[i * ny + i]) + 1))
            sym = 0;
      /* Cholesky succeeds with positive pivots */
      memcpy(L, Z, sizeof(double) * (size_t)ny * ny);
      for (int j = 0; j < ny && spd; j++) {
        double dd = L[j * ny + j];
        for (int k2 = 0; k2 < j; k2++)
          dd -= L[j * ny + k2] * L[j * ny + k2];
        if (!(dd > 0)) {
          spd = 0;
          break;
        }
        L[j * ny + j] = sqrt(dd);
        for (int i = j + 1; i < ny; i++) {
          double v = L[i * ny + j];
          for (int k2 = 0; k2 < j; k2++)
            v -= L[i * ny + k2] * L[j * ny + k2];
          L[i * ny + j] = v / L[j * ny + j];
        }
      }
    }
    if (k < 2000)
      CHECK(fmb_step(m, d, st, 0.01, &err) == FMB_OK);
  }
  CHECK(sym);
  CHECK(spd);
  free(L), free(ds);
  fmb_stepper_free(st);
  fmb_data_free(d);
  fmb_scenario_free(sc);
}

/* A synthetic rigid-flexible tree: free base B1, flexible B2 (random lumped masses and
 * modes, not normalized, damped) on a revolute hinge, rigid B3 on B1, and a flexible B4 with a
 * free hinge of its own. Checks the flexible body terms (eq. 89-92) through Lagrange. */
static fmb_modal *synthetic_modal(int N, int s, int moves_hinge) {
  fmb_modal *md = fmb_modal_alloc(N, s);
  for (int k = 0; k < N; k++) {
    md->node_mass[k] = 0.5 + 0.4 * tm_rand();
    md->node_pos[3 * k] = 0.3 * tm_rand();
    md->node_pos[3 * k + 1] = 0.02 * tm_rand();
    md->node_pos[3 * k + 2] = 2.0 * (k + 1.0) / N;
    for (int q = 0; q < 3 * s; q++)
      md->phi[(size_t)k * 3 * s + q] = 0.3 * tm_rand();
  }
  for (int i = 0; i < s; i++) {
    md->freq_hz[i] = 0.5 + i;
    md->zeta[i] = 0.02 * i;
  }
  if (moves_hinge) /* hinge-point deformation terms (eq. 55-73) */
    for (int q = 0; q < 3 * s; q++) {
      md->phi_t[q] = 0.1 * tm_rand();
      md->phi_r[q] = 0.3 * tm_rand();
    }
  return md;
}

static void test_lagrange_flexible(int moves_hinge) {
  fmb_modal *md2 = synthetic_modal(40, 3, moves_hinge), *md4 = synthetic_modal(25, 2, 0);
  static const int par[4] = {0, 1, 1, 0};
  static const fmb_hinge_type ty[4] = {FMB_HINGE_FREE, FMB_HINGE_REVOLUTE, FMB_HINGE_REVOLUTE,
                                       FMB_HINGE_FREE};
  fmb_model_spec *sp = fmb_model_spec_tree(4, par, ty, "synthetic");
  CHECK(sp != NULL);
  if (!sp)
    return;
  fmb_body_spec *b = sp->bodies;
  fmb_hinge_spec *h = sp->hinges;
  for (int i = 0; i < 4; i++) {
    b[i].mass = 50.0 / (i + 1);
    b[i].inertia[0] = 3, b[i].inertia[4] = 4, b[i].inertia[8] = 5;
    b[i].com[0] = 0.1 * i;
  }
  b[1].modal = fmb_modal_ref(md2);
  b[3].modal = fmb_modal_ref(md4);
  const double P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0};
  memcpy(h[2].D0, P1, sizeof P1);
  h[1].p[0] = 0.4, h[1].p[2] = 0.7, h[1].a[1] = 0.1;
  h[2].p[1] = -0.5, h[2].a[2] = 0.3;
  fmb_error err;
  fmb_model *m = fmb_model_compile(sp, &err);
  fmb_model_spec_free(sp);
  CHECK(m != NULL);
  if (m) {
    CHECK(fmb_model_ny(m) == 6 + 4 + 1 + 8);
    double r = lagrange_residual(m, NULL, 6);
    fprintf(stderr, "synthetic rigid-flexible tree%s: Lagrange residual (relative) %.2e\n",
            moves_hinge ? " (modes move the hinge point)" : "", r);
    CHECK(r < 1e-6);
    fmb_model_free(m);
  }
  fmb_modal_free(md2);
  fmb_modal_free(md4);
}

int main(void) {
  RUN_CASE(test_lagrange_flexible(0));
  RUN_CASE(test_lagrange_flexible(1));
  RUN_CASE(test_lagrange("models/pre_impact_rigid.yaml"));
  RUN_CASE(test_lagrange("models/post_impact_rigid.yaml"));
  RUN_CASE(test_Z_spd());
  TEST_MAIN_END();
}
