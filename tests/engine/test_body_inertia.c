/* Body terms (src/engine/body_inertia.c): the kinetic energy 1/2 V^T M V of a flexible body built
 * from the precomputed invariants equals the brute-force kinetic energy of its lumped masses,
 * sum 1/2 m_k |d/dt (r + A (s_k0 + Phi_k a))|^2, with node velocities from finite differences
 * of the node positions (conventions §5). Also: a zero-mode flexible body equals the rigid body
 * with the lumped masses' inertia. */
#include <math.h>
#include <string.h>

#include "engine/model_internal.h"
#include "engine/stages.h"
#include "testmodels.h"
#include "testutil.h"
#include "util/vec3.h"

static fmb_modal *synthetic(int N, int s) {
  fmb_modal *md = fmb_modal_alloc(N, s);
  for (int k = 0; k < N; k++) {
    md->node_mass[k] = 0.5 + 0.4 * tm_rand();
    md->node_pos[3 * k] = 0.5 * tm_rand();
    md->node_pos[3 * k + 1] = 0.05 * tm_rand();
    md->node_pos[3 * k + 2] = 3.0 * (k + 1.0) / N;
    for (int q = 0; q < 3 * s; q++)
      md->phi[(size_t)k * 3 * s + q] = 0.2 * tm_rand();
  }
  for (int i = 0; i < s; i++)
    md->freq_hz[i] = 1.0 + i;
  return md;
}

static fmb_model *two_body(fmb_modal *md, fmb_body_spec *b, fmb_hinge_spec *h) {
  memset(b, 0, 2 * sizeof *b);
  memset(h, 0, 2 * sizeof *h);
  strcpy(b[0].name, "B1");
  b[0].mass = 100;
  b[0].inertia[0] = 10, b[0].inertia[4] = 12, b[0].inertia[8] = 14;
  strcpy(b[1].name, "B2");
  b[1].modal = md;
  const char *c[6] = {"x1", "y1", "z1", "alpha1", "beta1", "gamma1"};
  strcpy(h[0].name, "H1"), strcpy(h[0].parent, "B0"), strcpy(h[0].child, "B1");
  h[0].type = FMB_HINGE_FREE;
  for (int k = 0; k < 6; k++)
    strcpy(h[0].coord[k], c[k]);
  strcpy(h[1].name, "H2"), strcpy(h[1].parent, "B1"), strcpy(h[1].child, "B2");
  h[1].type = FMB_HINGE_REVOLUTE;
  strcpy(h[1].coord[0], "q2");
  h[1].p[2] = 0.75, h[1].p[0] = 0.2;
  for (int i = 0; i < 2; i++)
    h[i].D0[0] = h[i].D0[4] = h[i].D0[8] = 1;
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "two_body");
  sp.n_bodies = 2, sp.n_hinges = 2, sp.bodies = b, sp.hinges = h;
  fmb_error err;
  return fmb_model_compile(&sp, &err);
}

/* node positions of body 1 (inertial) at the kinematics held in d */
static void nodes(const fmb_model *m, const fmb_data *d, const fmb_modal *md, const double *a,
                  double *out) {
  double r[3], A[9];
  fmb_data_body_pose(d, 1, r, A);
  int s = md->n_modes;
  for (int k = 0; k < md->n_nodes; k++) {
    double sk[3];
    for (int q = 0; q < 3; q++) {
      sk[q] = md->node_pos[3 * k + q];
      for (int i = 0; i < s; i++)
        sk[q] += md->phi[(size_t)k * 3 * s + q * s + i] * a[i];
    }
    double As[3];
    m3_mulv(As, A, sk);
    v3_add(out + 3 * k, r, As);
  }
  (void)m;
}

static void test_brute_force_energy(int moves_hinge) {
  fmb_modal *md = synthetic(60, 4);
  if (moves_hinge) /* modes that translate and rotate the hinge point (eq. 56, 62) */
    for (int q = 0; q < 3 * 4; q++) {
      md->phi_t[q] = 0.1 * tm_rand();
      md->phi_r[q] = 0.2 * tm_rand();
    }
  fmb_body_spec b[2];
  fmb_hinge_spec h[2];
  fmb_model *m = two_body(md, b, h);
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  int ny = m->ny, N = md->n_nodes;
  double *s = fmb_data_state(d);
  double *pp = calloc(3 * (size_t)N, 8), *pm = calloc(3 * (size_t)N, 8);
  double *y = calloc((size_t)ny, 8), *yd = calloc((size_t)ny, 8);
  double worst = 0;
  for (int tr = 0; tr < 5; tr++) {
    tm_random_state(m, s, 1.0, 1.0);
    memcpy(y, s, sizeof(double) * (size_t)ny);
    memcpy(yd, s + ny, sizeof(double) * (size_t)ny);
    fmb_outputs o;
    fmb_error err;
    CHECK(fmb_outputs_eval(m, d, &o, &err) == FMB_OK);
    double T = o.energy_kinetic, Tb = 0, hh = 1e-6;
    double *yy = calloc((size_t)ny, 8);
    for (int sg = -1; sg <= 1; sg += 2) {
      for (int i = 0; i < ny; i++)
        yy[i] = y[i] + sg * hh * yd[i];
      fmbi_stage_kinematics(m, d, yy, yd, 0, &err);
      nodes(m, d, md, yy + m->hinge[1].yoff + 1, sg > 0 ? pp : pm);
    }
    free(yy);
    for (int k = 0; k < N; k++) {
      double v[3];
      for (int q = 0; q < 3; q++)
        v[q] = (pp[3 * k + q] - pm[3 * k + q]) / (2 * hh);
      Tb += 0.5 * md->node_mass[k] * v3_dot(v, v);
    }
    /* plus the rigid base */
    worst = fmax(worst, 0); /* base energy handled by difference below */
    double Tbase;
    {
      const fmbi_body *b0 = &m->body[0];
      double *M = d->M + m->moff[0];
      fmb_outputs_eval(m, d, &o, &err);
      Tbase = 0;
      for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++)
          Tbase += 0.5 * d->V[b0->voff + r] * M[r * 6 + c] * d->V[b0->voff + c];
    }
    worst = fmax(worst, fabs((T - Tbase) - Tb) / Tb);
  }
  fprintf(stderr, "flexible body: invariant-based vs brute-force kinetic energy: %.2e\n", worst);
  CHECK(worst < 1e-8);
  free(pp), free(pm), free(y), free(yd);
  fmb_data_free(d);
  fmb_model_free(m);
  fmb_modal_free(md);
}

/* zero modes: the flexible body is the rigid body of its lumped masses */
static void test_zero_modes(void) {
  fmb_modal *md = synthetic(30, 0);
  fmb_body_spec b[2], br[2];
  fmb_hinge_spec h[2], hr[2];
  fmb_model *mf = two_body(md, b, h);
  /* rigid twin: mass, centroid and centroidal inertia of the nodes */
  double mt = 0, c[3] = {0, 0, 0}, I[9] = {0};
  for (int k = 0; k < md->n_nodes; k++) {
    mt += md->node_mass[k];
    v3_axpy(c, md->node_mass[k], md->node_pos + 3 * k);
  }
  v3_scale(c, c, 1.0 / mt);
  for (int k = 0; k < md->n_nodes; k++) {
    double x[3];
    v3_sub(x, md->node_pos + 3 * k, c);
    double xx = v3_dot(x, x);
    for (int r = 0; r < 3; r++)
      for (int q = 0; q < 3; q++)
        I[3 * r + q] += md->node_mass[k] * ((r == q ? xx : 0) - x[r] * x[q]);
  }
  fmb_model *mr = two_body(md, br, hr);
  fmb_model_free(mr);
  br[1].modal = NULL;
  br[1].mass = mt;
  v3_copy(br[1].com, c);
  memcpy(br[1].inertia, I, sizeof I);
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "rigid twin");
  sp.n_bodies = 2, sp.n_hinges = 2, sp.bodies = br, sp.hinges = hr;
  fmb_error err;
  mr = fmb_model_compile(&sp, &err);
  CHECK(mf && mr);
  if (mf && mr) {
    fmb_data *df = fmb_data_create(mf, NULL, NULL), *dr = fmb_data_create(mr, NULL, NULL);
    int ns = fmb_model_nstate(mf), ny = fmb_model_ny(mf);
    CHECK(ns == fmb_model_nstate(mr));
    double *s = calloc((size_t)ns, 8), *a = calloc((size_t)ns, 8), *r = calloc((size_t)ns, 8);
    double worst = 0;
    for (int tr = 0; tr < 5; tr++) {
      tm_random_state(mf, s, 1.0, 1.0);
      CHECK(fmb_forward(mf, df, 0, s, a, &err) == FMB_OK);
      CHECK(fmb_forward(mr, dr, 0, s, r, &err) == FMB_OK);
      for (int i = 0; i < ny; i++)
        worst = fmax(worst, fabs(a[ny + i] - r[ny + i]) / (1 + fabs(r[ny + i])));
    }
    fprintf(stderr, "zero-mode flexible body vs rigid twin: %.2e\n", worst);
    CHECK(worst < 1e-11);
    free(s), free(a), free(r);
    fmb_data_free(df);
    fmb_data_free(dr);
  }
  fmb_model_free(mf);
  fmb_model_free(mr);
  fmb_modal_free(md);
}

int main(void) {
  RUN_CASE(test_brute_force_energy(0));
  RUN_CASE(test_brute_force_energy(1));
  RUN_CASE(test_zero_modes());
  TEST_MAIN_END();
}
