/* Geometric stiffening (src/engine/body_geometric.c, docs/stiffening.md): the frequencies of
 * the spinning cantilever against Wright et al. (1982); every path agreeing on a model whose
 * twelve load-case matrices are all non-zero; energy and momentum conserved with stiffening
 * on (the conserved energy is 1/2 V^T M V + 1/2 a^T K a with the geometric terms of M); the
 * modal file's block through write, read, keep-k-modes and mirror. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "testmodels.h"
#include "testutil.h"

/* eigenvalues of a small symmetric matrix A[n][n] (cyclic Jacobi), ascending */
static void sym_eigenvalues(int n, double *A, double *ev) {
  for (int sweep = 0; sweep < 100; sweep++) {
    double off = 0;
    for (int p = 0; p < n; p++)
      for (int q = p + 1; q < n; q++)
        off += A[p * n + q] * A[p * n + q];
    if (off < 1e-30)
      break;
    for (int p = 0; p < n; p++)
      for (int q = p + 1; q < n; q++) {
        double apq = A[p * n + q];
        if (fabs(apq) < 1e-300)
          continue;
        double th = 0.5 * atan2(2 * apq, A[q * n + q] - A[p * n + p]), c = cos(th), s = sin(th);
        for (int k = 0; k < n; k++) { /* columns p, q */
          double akp = A[k * n + p], akq = A[k * n + q];
          A[k * n + p] = c * akp - s * akq, A[k * n + q] = s * akp + c * akq;
        }
        for (int k = 0; k < n; k++) { /* rows p, q */
          double apk = A[p * n + k], aqk = A[q * n + k];
          A[p * n + k] = c * apk - s * aqk, A[q * n + k] = s * apk + c * aqk;
        }
      }
  }
  for (int i = 0; i < n; i++)
    ev[i] = A[i * n + i];
  for (int i = 0; i < n; i++) /* sort */
    for (int j = i + 1; j < n; j++)
      if (ev[j] < ev[i]) {
        double t = ev[i];
        ev[i] = ev[j], ev[j] = t;
      }
}

static int no_accel(double t, const double *s, double *ydd, void *u) {
  (void)t, (void)s, (void)u, (void)ydd;
  return 0;
}

/* Nondimensional frequencies omega / sqrt(EI / (rho A L^4)) of the uniform cantilever
 * spinning at T sqrt(EI / (rho A L^4)) about an axis through its root, flapwise (out of the
 * plane of rotation): Wright, Smith, Thresher and Wang, J. Appl. Mech. 49 (1982), Table 1,
 * hub radius 0, modes 1-3, T = 0 .. 10. */
static const double wright[11][3] = {
    {3.5160, 22.0345, 61.6972},  {3.6816, 22.1810, 61.8418}, {4.1373, 22.6149, 62.2732},
    {4.7973, 23.3203, 62.9850},  {5.5850, 24.2733, 63.9668}, {6.4495, 25.4461, 65.2050},
    {7.3604, 26.8091, 66.6840},  {8.2996, 28.3341, 68.3860}, {9.2568, 29.9954, 70.2930},
    {10.2257, 31.7705, 72.3867}, {11.2023, 33.6404, 74.6493}};

/* The spinning beam's frequencies from fmb_forward: K_eff = -d(a'')/da at a = 0 with the hub
 * turning at constant rate, per bending plane (plane c: modes c, c + 2, ...; no Coriolis
 * coupling between the planes or with the axial motion, which the modes leave out). */
static void spinning_frequencies(const fmb_model *m, fmb_data *d, double Om, int plane,
                                 double *nd) {
  int nq = fmb_model_nq(m), s = 4, idx[4];
  double *st = calloc((size_t)fmb_model_nstate(m), 8), *ds = calloc((size_t)fmb_model_nstate(m), 8);
  double *dm = calloc((size_t)fmb_model_nstate(m), 8), K[16], ev[4], eps = 1e-6;
  fmb_error err;
  st[0] = 0.3, st[nq] = Om; /* hub angle and rate */
  for (int i = 0; i < s; i++)
    idx[i] = 2 + plane + 2 * i; /* a2_(plane + 2 i + 1) */
  for (int j = 0; j < s; j++) {
    st[idx[j]] = eps;
    CHECK(fmb_forward(m, d, 0, st, ds, &err) == FMB_OK);
    st[idx[j]] = -eps;
    CHECK(fmb_forward(m, d, 0, st, dm, &err) == FMB_OK);
    st[idx[j]] = 0;
    for (int i = 0; i < s; i++)
      K[i * s + j] = -(ds[nq + idx[i]] - dm[nq + idx[i]]) / (2 * eps);
  }
  for (int i = 0; i < s; i++)
    for (int j = 0; j < i; j++)
      K[i * s + j] = K[j * s + i] = 0.5 * (K[i * s + j] + K[j * s + i]);
  sym_eigenvalues(s, K, ev);
  double wref = sqrt(14000.0 / (1.2 * 1e4));
  for (int i = 0; i < s; i++)
    nd[i] = sqrt(ev[i]) / wref;
  free(st), free(ds), free(dm);
}

/* Flapwise against Wright et al. within 0.5 %, and chordwise (in the plane of rotation,
 * softened by the centrifugal term) against sqrt(lambda_f^2 - T^2), for T = 0 .. 10; the
 * linear model has no stiffening: its flap frequencies stay those at rest. */
static void test_rotating_frequencies(void) {
  fmb_model *m = tm_load("models/krb_beam.yaml"), *ml = tm_load("models/krb_beam_linear.yaml");
  CHECK(m && ml);
  if (!m || !ml)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL), *dl = fmb_data_create(ml, NULL, NULL);
  for (int c = 0; c < 2; c++) {
    fmb_data *x = c ? dl : d;
    fmb_data_set_prescribed(x, 0, 1), fmb_data_set_prescribed(x, 1, 1);
    fmb_data_set_prescribe_fn(x, no_accel, NULL);
  }
  double worst = 0, worst_c = 0, wref = sqrt(14000.0 / (1.2 * 1e4));
  for (int T = 0; T <= 10; T++) {
    double f[4], ch[4], lin[4];
    spinning_frequencies(m, d, T * wref, 1, f);
    spinning_frequencies(m, d, T * wref, 0, ch);
    spinning_frequencies(ml, dl, T * wref, 1, lin);
    for (int i = 0; i < 3; i++) {
      double e = fabs(f[i] / wright[T][i] - 1);
      double lc = sqrt(wright[T][i] * wright[T][i] - T * T), ec = fabs(ch[i] / lc - 1);
      worst = fmax(worst, e), worst_c = fmax(worst_c, ec);
      CHECK(e < 0.005);
      CHECK(ec < 0.005);
      CHECK(fabs(lin[i] / wright[0][i] - 1) < 0.005);
    }
    if (T % 5 == 0 || T == 4)
      printf("T = %2d: flap %.4f %.4f %.4f (Wright %.4f %.4f %.4f), chord %.4f, linear flap "
             "%.4f\n",
             T, f[0], f[1], f[2], wright[T][0], wright[T][1], wright[T][2], ch[0], lin[0]);
  }
  printf("rotating cantilever, T = 0..10, modes 1-3: worst flap error %.3f %%, chord %.3f %%\n",
         100 * worst, 100 * worst_c);
  fmb_data_free(d), fmb_data_free(dl);
  fmb_model_free(m), fmb_model_free(ml);
}

/* Random modal data with every load-case matrix random and symmetric. */
static fmb_modal *random_modal(int nn, int s, int n_attach) {
  fmb_modal *md = fmb_modal_alloc(nn, s);
  fmb_modal_alloc_attachments(md, n_attach);
  for (int k = 0; k < nn; k++) {
    md->node_mass[k] = 0.5 + 0.3 * tm_rand();
    for (int c = 0; c < 3; c++)
      md->node_pos[3 * k + c] = tm_rand() + (c == 0 ? 1.5 : 0);
    for (int c = 0; c < 3 * s; c++)
      md->phi[(size_t)k * 3 * s + c] = 0.2 * tm_rand();
  }
  for (int i = 0; i < s; i++)
    md->freq_hz[i] = 1 + i, md->zeta[i] = 0;
  for (int j = 0; j < n_attach; j++) { /* at node j */
    memcpy(md->attach_point + 3 * j, md->node_pos + 3 * j, 3 * sizeof(double));
    for (int c = 0; c < 3 * s; c++)
      md->attach_phi_t[3 * s * j + c] = 0.2 * tm_rand(),
                                   md->attach_phi_r[3 * s * j + c] = 0.1 * tm_rand();
  }
  fmb_modal_alloc_geometric(md);
  for (int l = 0; l < md->n_kg; l++)
    for (int i = 0; i < s; i++)
      for (int j = 0; j <= i; j++)
        md->kg[(l * s + i) * s + j] = md->kg[(l * s + j) * s + i] = 0.3 * tm_rand();
  return md;
}

/* B1 rigid on a free hinge; B2 flexible with stiffening on a revolute hinge of B1, carrying
 * the rigid B4 on a revolute hinge at its attachment point (the force load cases); B3
 * flexible with stiffening on its own free hinge. */
static fmb_model *stiff_model(int stiffening) {
  fmb_modal *md[2] = {random_modal(15, 3, 1), random_modal(12, 2, 0)};
  fmb_body_spec b[4];
  fmb_hinge_spec h[4];
  memset(b, 0, sizeof b), memset(h, 0, sizeof h);
  const char *bn[4] = {"B1", "B2", "B3", "B4"}, *par[4] = {"B0", "B1", "B0", "B2"};
  for (int i = 0; i < 4; i++) {
    strcpy(b[i].name, bn[i]);
    strcpy(h[i].child, bn[i]), strcpy(h[i].parent, par[i]);
    snprintf(h[i].name, sizeof h[i].name, "H%d", i + 1);
    h[i].D0[0] = h[i].D0[4] = h[i].D0[8] = 1;
    h[i].type = i == 1 || i == 3 ? FMB_HINGE_REVOLUTE : FMB_HINGE_FREE;
    for (int k = 0; k < (h[i].type == FMB_HINGE_REVOLUTE ? 1 : 6); k++)
      snprintf(h[i].coord[k], sizeof h[i].coord[k], "c%d_%d", i + 1, k);
  }
  b[0].mass = 20, b[0].inertia[0] = 3, b[0].inertia[4] = 4, b[0].inertia[8] = 5;
  b[1].modal = md[0], b[2].modal = md[1];
  b[1].geometric_stiffening = b[2].geometric_stiffening = stiffening;
  h[1].p[0] = 0.5, h[1].p[2] = 0.3, h[1].axis[0] = 0.6, h[1].axis[2] = 0.8;
  b[3].mass = 3, b[3].inertia[0] = 0.5, b[3].inertia[4] = 0.7, b[3].inertia[8] = 0.9;
  memcpy(h[3].p, md[0]->attach_point, 3 * sizeof(double));
  h[3].a[0] = 0.4, h[3].axis[1] = 1.0;
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "synthetic");
  sp.n_bodies = sp.n_hinges = 4, sp.bodies = b, sp.hinges = h;
  fmb_error err;
  fmb_model *m = fmb_model_compile(&sp, &err);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  fmb_modal_free(md[0]), fmb_modal_free(md[1]);
  return m;
}

/* Every path against the reference (Jourdain + Gauss) to 1e-11, and the geometric terms do
 * change the accelerations (the check would be empty otherwise). */
static void test_paths_agree(void) {
  tm_rng = 1234567ull;
  fmb_model *m = stiff_model(1);
  tm_rng = 1234567ull;
  fmb_model *ml = stiff_model(0);
  CHECK(m && ml);
  if (!m || !ml)
    return;
  const fmb_assembly_kind as[4] = {FMB_ASSEMBLY_JOURDAIN, FMB_ASSEMBLY_COMPOSITE,
                                   FMB_ASSEMBLY_COMPOSITE, FMB_ASSEMBLY_ARTICULATED};
  const fmb_solver_kind so[4] = {FMB_SOLVER_GAUSS, FMB_SOLVER_GAUSS, FMB_SOLVER_CHOLESKY,
                                 FMB_SOLVER_GAUSS};
  fmb_data *d[4];
  for (int p = 0; p < 4; p++) {
    fmb_options o;
    fmb_options_default(&o);
    o.assembly = as[p], o.solver = so[p];
    d[p] = fmb_data_create(m, &o, NULL);
  }
  fmb_data *dl = fmb_data_create(ml, NULL, NULL);
  int ny = fmb_model_ny(m), ns = fmb_model_nstate(m);
  double *s = calloc((size_t)ns, 8), *ref = calloc((size_t)ns, 8), *x = calloc((size_t)ns, 8);
  double worst = 0, change = 0;
  fmb_error err;
  for (int tr = 0; tr < 10; tr++) {
    tm_random_state(m, s, 1.0, 1.0);
    for (int i = 0; i < ny; i++) /* modal amplitudes */
      s[i] *= fmb_model_coord_name(m, i)[0] == 'a' ? 0.1 : 1.0;
    CHECK(fmb_forward(m, d[0], 0, s, ref, &err) == FMB_OK);
    double sc = 0;
    for (int i = 0; i < ny; i++)
      sc = fmax(sc, fabs(ref[ny + i]));
    for (int p = 1; p < 4; p++) {
      fmb_status rc = fmb_forward(m, d[p], 0, s, x, &err);
      CHECK(rc == FMB_OK);
      if (rc != FMB_OK) {
        char buf[1024];
        fprintf(stderr, "path %d: %s\n", p, fmb_error_format(&err, buf, sizeof buf));
        break;
      }
      for (int i = 0; i < ny; i++)
        worst = fmax(worst, fabs(x[ny + i] - ref[ny + i]) / sc);
    }
    CHECK(fmb_forward(ml, dl, 0, s, x, &err) == FMB_OK);
    for (int i = 0; i < ny; i++)
      change = fmax(change, fabs(x[ny + i] - ref[ny + i]) / sc);
  }
  printf("stiffening on, every path vs Jourdain + Gauss: %.2e (relative); the geometric terms "
         "change the accelerations by %.2e\n",
         worst, change);
  CHECK(worst < 1e-11);
  CHECK(change > 1e-3);
  for (int p = 0; p < 4; p++)
    fmb_data_free(d[p]);
  fmb_data_free(dl);
  free(s), free(ref), free(x);
  fmb_model_free(m), fmb_model_free(ml);
}

/* Zero inputs, free-floating: energy, momentum and angular momentum kept to the integrator's
 * accuracy with stiffening on (RK4, dt 1e-3 over 2 s: 5 orders below the changes the terms
 * make). */
static void test_conservation(void) {
  tm_rng = 99ull;
  fmb_model *m = stiff_model(1);
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_RK4, fmb_model_nstate(m));
  int ny = fmb_model_ny(m);
  double *s = fmb_data_state(d);
  tm_random_state(m, s, 0.3, 0.8);
  for (int i = 0; i < ny; i++) /* modal amplitudes */
    s[i] *= fmb_model_coord_name(m, i)[0] == 'a' ? 0.3 : 1.0;
  fmb_outputs o0, o1;
  fmb_error err;
  CHECK(fmb_outputs_eval(m, d, &o0, &err) == FMB_OK);
  for (int k = 0; k < 2000; k++)
    if (fmb_step(m, d, st, 1e-3, &err) != FMB_OK) {
      char buf[1024];
      CHECK(!fprintf(stderr, "step %d: %s\n", k, fmb_error_format(&err, buf, sizeof buf)));
      break;
    }
  CHECK(fmb_outputs_eval(m, d, &o1, &err) == FMB_OK);
  double E0 = o0.energy_kinetic + o0.energy_elastic, E1 = o1.energy_kinetic + o1.energy_elastic;
  double dp = 0, dL = 0;
  for (int r = 0; r < 3; r++) {
    dp = fmax(dp, fabs(o1.momentum[r] - o0.momentum[r]) / o0.momentum_scale);
    dL = fmax(dL, fabs(o1.angmom[r] - o0.angmom[r]) / o0.angmom_scale);
  }
  printf("stiffening on, 2 s free: energy drift %.2e (of %.4g J), momentum %.2e, angular "
         "momentum %.2e (relative)\n",
         fabs(E1 - E0) / E0, E0, dp, dL);
  CHECK(fabs(E1 - E0) < 1e-8 * E0);
  CHECK(dp < 1e-10 && dL < 1e-10);
  (void)ny;
  fmb_stepper_free(st);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* The block survives write -> read bit for bit; modes: 2 keeps the leading 2 x 2 blocks;
 * mirror: z flips the signs of the odd load cases of a reflection. */
static void test_modal_block(void) {
  tm_rng = 7ull;
  fmb_modal *md = random_modal(6, 3, 0);
  for (int k = 0; k < 6; k++) /* mass-normalize roughly: the reader asks normalize */
    md->node_mass[k] = 1.0;
  const char *path = "test_kg.fmbmodal.yaml";
  fmb_error err;
  CHECK(fmb_modal_write(path, md, "test", &err) == FMB_OK);
  fmb_modal_load_options o;
  fmb_modal_load_options_default(&o);
  o.normalize = 1, o.norm_tol = 1e300;
  fmb_modal *rd = fmb_modal_load(path, &o, &err);
  CHECK(rd != NULL);
  if (!rd) {
    fmb_modal_free(md);
    return;
  }
  /* normalize rescales mode i by c_i: K_ij by c_i c_j; undo through the shapes */
  double c[3];
  for (int i = 0; i < 3; i++)
    c[i] = rd->phi[i] / md->phi[i];
  double worst = 0;
  for (int l = 0; l < 12; l++)
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        worst = fmax(worst,
                     fabs(rd->kg[(l * 3 + i) * 3 + j] - c[i] * c[j] * md->kg[(l * 3 + i) * 3 + j]));
  CHECK(worst < 1e-12);
  o.n_modes = 2, o.mirror_z = 1;
  fmb_modal *tr = fmb_modal_load(path, &o, &err);
  CHECK(tr && tr->n_kg == 12);
  const double sign[12] = {1, 1, 1, 1, -1, -1, -1, -1, 1, 1, 1, -1};
  for (int l = 0; tr && l < 12; l++)
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++)
        CHECK(fabs(tr->kg[(l * 2 + i) * 2 + j] - sign[l] * rd->kg[(l * 3 + i) * 3 + j]) <
              1e-12 * (1 + fabs(rd->kg[(l * 3 + i) * 3 + j])));
  remove(path);
  fmb_modal_free(tr), fmb_modal_free(rd), fmb_modal_free(md);
}

int main(void) {
  RUN_CASE(test_rotating_frequencies());
  RUN_CASE(test_paths_agree());
  RUN_CASE(test_conservation());
  RUN_CASE(test_modal_block());
  TEST_MAIN_END();
}
