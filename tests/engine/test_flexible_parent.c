/* Hinges on flexible parents (src/engine/hinges.c attachment frames, and every assembly path): a
 * tree in which a flexible body carries a rigid link and a second flexible body (whose own
 * modes move its hinge point), which carries a rigid link in turn. Checked against
 * finite differences of the positions (velocities, accelerations), against Lagrange's
 * equations from the kinetic energy alone, across all computational paths, and for
 * momentum and energy conservation along a free motion. */
#include <math.h>
#include <string.h>

#include "engine/model_internal.h"
#include "engine/stages.h"
#include "testjacobian.h"
#include "testkinematics.h"
#include "testlagrange.h"
#include "testmodels.h"
#include "testutil.h"
#include "util/vec3.h"

static fmb_modal *link_modes(int N, int s, double len, int n_attach) {
  fmb_modal *md = fmb_modal_alloc(N, s);
  for (int k = 0; k < N; k++) {
    md->node_mass[k] = 0.4 + 0.2 * tm_rand();
    md->node_pos[3 * k] = 0.2 * tm_rand();
    md->node_pos[3 * k + 1] = 0.05 * tm_rand();
    md->node_pos[3 * k + 2] = len * (k + 1.0) / N;
    for (int q = 0; q < 3 * s; q++)
      md->phi[(size_t)k * 3 * s + q] = 0.2 * tm_rand();
  }
  for (int i = 0; i < s; i++)
    md->freq_hz[i] = 0.5 + i, md->zeta[i] = 0.0;
  fmb_modal_alloc_attachments(md, n_attach);
  for (int q = 0; q < n_attach; q++) {
    md->attach_point[3 * q + 2] = len * (q + 1.0) / n_attach;
    md->attach_point[3 * q] = 0.1 * q;
    for (int c = 0; c < 3 * s; c++) {
      md->attach_phi_t[(size_t)q * 3 * s + c] = 0.2 * tm_rand();
      md->attach_phi_r[(size_t)q * 3 * s + c] = 0.3 * tm_rand();
    }
  }
  return md;
}

static fmb_modal *md2, *md4;

/* B1 free rigid base; B2 flexible on B1; B3 rigid on B2 (attachment 0); B4 flexible on B2
 * (attachment 1), modes moving its hinge point; B5 rigid on B4 (its attachment 0). */
static fmb_model *build(fmb_error *err, int bad_point) {
  fmb_body_spec b[5];
  fmb_hinge_spec h[5];
  memset(b, 0, sizeof b);
  memset(h, 0, sizeof h);
  const char *bn[5] = {"B1", "B2", "B3", "B4", "B5"}, *par[5] = {"B0", "B1", "B2", "B2", "B4"};
  for (int i = 0; i < 5; i++) {
    strcpy(b[i].name, bn[i]);
    strcpy(h[i].child, bn[i]);
    strcpy(h[i].parent, par[i]);
    snprintf(h[i].name, sizeof h[i].name, "H%d", i + 1);
    h[i].D0[0] = h[i].D0[4] = h[i].D0[8] = 1;
    h[i].type = i ? FMB_HINGE_REVOLUTE : FMB_HINGE_FREE;
    if (i)
      snprintf(h[i].coord[0], sizeof h[i].coord[0], "q%d", i + 1);
    else
      for (int k = 0; k < 6; k++)
        snprintf(h[i].coord[k], sizeof h[i].coord[k], "c%d", k);
    h[i].line = 10 + i;
  }
  b[0].mass = 40, b[0].inertia[0] = 4, b[0].inertia[4] = 5, b[0].inertia[8] = 6;
  b[2].mass = 3, b[2].inertia[0] = 0.2, b[2].inertia[4] = 0.3, b[2].inertia[8] = 0.25;
  b[4].mass = 2, b[4].inertia[0] = 0.1, b[4].inertia[4] = 0.15, b[4].inertia[8] = 0.2;
  b[4].com[1] = 0.1;
  b[1].modal = md2;
  b[3].modal = md4;
  const double P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0};
  h[1].p[2] = 0.5;
  v3_copy(h[2].p, md2->attach_point); /* attachment 0 of B2 */
  h[2].a[2] = 0.3;
  memcpy(h[2].D0, P1, sizeof P1);
  v3_copy(h[3].p, md2->attach_point + 3); /* attachment 1 of B2 */
  v3_copy(h[4].p, md4->attach_point);
  h[4].a[0] = 0.2;
  if (bad_point)
    h[2].p[2] += 0.01;
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "flexible_parent");
  sp.n_bodies = sp.n_hinges = 5, sp.bodies = b, sp.hinges = h;
  return fmb_model_compile(&sp, err);
}

static void test_kinematics(const fmb_model *m) {
  double wv, ww, wa;
  tk_check_recursions(m, 0.6, 0.7, &wv, &ww, &wa);
  fprintf(stderr, "flexible parents: worst rel. error v %.2e, omega %.2e, dV/dt %.2e\n", wv, ww,
          wa);
  CHECK(wv < 1e-8);
  CHECK(ww < 1e-8);
  CHECK(wa < 1e-7);
}

static void test_paths_and_lagrange(const fmb_model *m) {
  const fmb_assembly_kind as[3] = {FMB_ASSEMBLY_JOURDAIN, FMB_ASSEMBLY_COMPOSITE,
                                   FMB_ASSEMBLY_ARTICULATED};
  for (int k = 0; k < 3; k++) {
    fmb_options o;
    fmb_options_default(&o);
    o.assembly = as[k];
    double r = lagrange_residual(m, &o, 4);
    fprintf(stderr, "flexible parents, assembly %d: Lagrange residual %.2e\n", (int)as[k], r);
    CHECK(r < 1e-6);
  }
  /* all paths agree with the reference */
  fmb_options ref, o;
  fmb_options_default(&ref);
  ref.assembly = FMB_ASSEMBLY_JOURDAIN;
  fmb_data *dr = fmb_data_create(m, &ref, NULL);
  int ns = m->nstate, ny = m->ny;
  double *s = calloc((size_t)ns, 8), *a = calloc((size_t)ns, 8), *b = calloc((size_t)ns, 8);
  double worst = 0;
  for (int p = 0; p < 4; p++) {
    fmb_options_default(&o);
    o.assembly = p < 2 ? FMB_ASSEMBLY_COMPOSITE
                       : (p == 2 ? FMB_ASSEMBLY_ARTICULATED : FMB_ASSEMBLY_JOURDAIN);
    o.solver = p == 1 ? FMB_SOLVER_TREE : (p == 3 ? FMB_SOLVER_TREE : FMB_SOLVER_GAUSS);
    fmb_data *d = fmb_data_create(m, &o, NULL);
    for (int tr = 0; tr < 5; tr++) {
      tm_random_state(m, s, 0.8, 0.8);
      fmb_error err;
      CHECK(fmb_forward(m, dr, 0, s, a, &err) == FMB_OK);
      CHECK(fmb_forward(m, d, 0, s, b, &err) == FMB_OK);
      double sc = 0;
      for (int i = 0; i < ny; i++)
        sc = fmax(sc, fabs(a[ny + i]));
      for (int i = 0; i < ny; i++)
        worst = fmax(worst, fabs(a[ny + i] - b[ny + i]) / sc);
    }
    fmb_data_free(d);
  }
  fprintf(stderr, "flexible parents: all paths vs reference %.2e\n", worst);
  CHECK(worst < 1e-10);
  free(s), free(a), free(b);
  fmb_data_free(dr);
}

static void test_conservation(const fmb_model *m) {
  double drift[2] = {0, 0};
  for (int pass = 0; pass < 2; pass++) {
    double h = pass ? 0.0025 : 0.005;
    fmb_data *d = fmb_data_create(m, NULL, NULL);
    fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, m->nstate);
    double *s = fmb_data_state(d);
    for (int i = 0; i < m->ny; i++)
      s[m->ny + i] = 0.1 * sin(1.0 + i);
    fmb_outputs o0, o;
    fmb_error err;
    fmb_outputs_eval(m, d, &o0, &err);
    double e0 = o0.energy_kinetic + o0.energy_elastic, worst = 0;
    for (int k = 0; k < (int)lround(5.0 / h); k++) {
      if (fmb_step(m, d, st, h, &err) != FMB_OK) {
        CHECK(0);
        break;
      }
      fmb_outputs_eval(m, d, &o, &err);
      worst = fmax(worst, fabs(o.energy_kinetic + o.energy_elastic - e0) / e0);
      for (int r = 0; r < 3; r++) {
        worst = fmax(worst, fabs(o.momentum[r] - o0.momentum[r]) / o.momentum_scale);
        worst = fmax(worst, fabs(o.angmom[r] - o0.angmom[r]) / o.angmom_scale);
      }
    }
    drift[pass] = worst;
    fmb_stepper_free(st);
    fmb_data_free(d);
  }
  fprintf(stderr,
          "flexible parents: energy/momentum drift over 5 s %.2e (dt 0.005), %.2e "
          "(dt 0.0025), ratio %.1f\n",
          drift[0], drift[1], drift[0] / drift[1]);
  CHECK(drift[1] < 1e-8);
  CHECK(drift[0] / drift[1] > 12);
}

/* the Jacobians (jacobian.c) through flexible parents and a hinge point moved by its child's
 * modes: against differences of the positions and rotations, J ẏ against the velocities */
static void test_jacobians(const fmb_model *m) {
  fmb_data *d = fmb_data_create(m, NULL, NULL), *d2 = fmb_data_create(m, NULL, NULL);
  double *s = calloc((size_t)m->nstate, sizeof(double));
  tj_result w = {0, 0, 0};
  for (int tr = 0; tr < 3; tr++) {
    tj_random_state(m, s, 0.6, 0.7);
    for (int b = 0; b < m->n; b++) {
      double pt[3] = {tm_rand(), tm_rand(), tm_rand()};
      tj_result r = tj_check_point(m, d, d2, s, b, pt, 1e-6);
      tj_worst(&w, &r);
    }
  }
  fprintf(stderr,
          "flexible parents, Jacobians: worst rel. error position %.2e, rotation %.2e, "
          "J ydot %.2e\n",
          w.pos, w.rot, w.vel);
  CHECK(w.pos < 1e-8);
  CHECK(w.rot < 1e-8);
  CHECK(w.vel < 1e-12);
  free(s);
  fmb_data_free(d), fmb_data_free(d2);
}

int main(void) {
  md2 = link_modes(30, 3, 2.0, 2);
  md4 = link_modes(25, 2, 1.5, 1);
  for (int c = 0; c < 3 * 2; c++)
    md4->phi_t[c] = 0.1 * tm_rand(), md4->phi_r[c] = 0.2 * tm_rand();
  fmb_error err;
  fmb_model *m = build(&err, 0);
  CHECK(m != NULL);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  } else {
    CHECK(fmb_model_ny(m) == 6 + 4 + 1 + 3 + 1);
    RUN_CASE(test_kinematics(m));
    RUN_CASE(test_paths_and_lagrange(m));
    RUN_CASE(test_conservation(m));
    RUN_CASE(test_jacobians(m));
    fmb_model_free(m);
  }
  /* a hinge on a flexible parent away from every attachment point is refused */
  m = build(&err, 1);
  CHECK(m == NULL);
  CHECK(err.status == FMB_ERR_INPUT && strcmp(err.where, "H3") == 0 && err.line == 12);
  CHECK(strstr(err.msg, "attachment") != NULL);
  fmb_model_free(m);
  fmb_modal_free(md2);
  fmb_modal_free(md4);
  TEST_MAIN_END();
}
