/* Prismatic hinges and general hinge axes (src/engine/hinges.c, conventions §3) on every
 * computational path: a tree mixing a free base, revolute hinges with axes off z and
 * rotated D0, prismatic hinges with axes off z, a root-clamped flexible child on a prismatic
 * hinge, and a flexible parent carrying a prismatic hinge and a general-axis revolute hinge
 * (to a child whose modes move its hinge point) at its attachment points; bodies with
 * products of inertia and offset centroids. Checked against finite differences of the
 * positions, Lagrange's equations from the kinetic energy alone, the reference path, the
 * conservation of momentum in a free motion, the hinge-frame form of a general axis and the
 * geometry of a prismatic hinge written out. */
#include <math.h>
#include <string.h>

#include "engine/model_internal.h"
#include "testkinematics.h"
#include "testlagrange.h"
#include "testmodels.h"
#include "testutil.h"
#include "util/vec3.h"

/* D = Rz(yaw) Ry(pitch) Rx(roll), as a URDF rpy */
static void rpy(double r, double p, double y, double D[9]) {
  double X[9] = {1, 0, 0, 0, cos(r), -sin(r), 0, sin(r), cos(r)};
  double Y[9] = {cos(p), 0, sin(p), 0, 1, 0, -sin(p), 0, cos(p)};
  double Z[9] = {cos(y), -sin(y), 0, sin(y), cos(y), 0, 0, 0, 1}, ZY[9];
  m3_mul(ZY, Z, Y);
  m3_mul(D, ZY, X);
}

/* a symmetric positive definite inertia with products of inertia */
static void inertia(double s, double I[9]) {
  const double J[9] = {4, 0.3, -0.2, 0.3, 5, 0.1, -0.2, 0.1, 6};
  for (int k = 0; k < 9; k++)
    I[k] = s * J[k];
}

static fmb_modal *link_modes(int N, int s, double len, int n_attach, int moving) {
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
  for (int c = 0; moving && c < 3 * s; c++)
    md->phi_t[c] = 0.1 * tm_rand(), md->phi_r[c] = 0.2 * tm_rand();
  return md;
}

static fmb_modal *md_clamped, *md_parent, *md_moving;

static void set_hinge(fmb_hinge_spec *h, const char *name, fmb_hinge_type type, const char *par,
                      const char *child, int line) {
  memset(h, 0, sizeof *h);
  snprintf(h->name, sizeof h->name, "%s", name);
  snprintf(h->parent, sizeof h->parent, "%s", par);
  snprintf(h->child, sizeof h->child, "%s", child);
  h->type = type;
  h->D0[0] = h->D0[4] = h->D0[8] = 1;
  h->line = line;
  if (type == FMB_HINGE_FREE)
    for (int k = 0; k < 6; k++)
      snprintf(h->coord[k], sizeof h->coord[k], "c%s_%d", name, k);
  else
    snprintf(h->coord[0], sizeof h->coord[0], "%c%s", type == FMB_HINGE_PRISMATIC ? 's' : 'q',
             name + 1);
}

static void set_rigid(fmb_body_spec *b, const char *name, double mass, double is, double cx,
                      double cy, double cz) {
  memset(b, 0, sizeof *b);
  snprintf(b->name, sizeof b->name, "%s", name);
  b->mass = mass;
  inertia(is, b->inertia);
  v3_set(b->com, cx, cy, cz);
}

/* B1 free (rigid); B2 on a general-axis revolute H2 (rotated D0); B3 on a prismatic H3 on B2;
 * B4 flexible, root-clamped, on a prismatic H4 on B3; B5 flexible on the revolute H5 (axis z)
 * on B1; B6 rigid on a prismatic H6 at B5's attachment 0; B7 flexible (modes moving its
 * hinge point) on a general-axis revolute H7 at B5's attachment 1. bad: H4's child is B7's
 * kind (modes that move the hinge point), which the compiler refuses. */
static fmb_model *build(fmb_error *err, int bad) {
  fmb_body_spec b[7];
  fmb_hinge_spec h[7];
  set_rigid(&b[0], "B1", 40, 1.0, 0.1, -0.05, 0.2);
  set_rigid(&b[1], "B2", 5, 0.2, 0.05, 0.1, 0.0);
  set_rigid(&b[2], "B3", 3, 0.1, 0.1, 0.0, -0.1);
  memset(&b[3], 0, sizeof b[3]);
  strcpy(b[3].name, "B4");
  b[3].modal = bad ? md_moving : md_clamped;
  memset(&b[4], 0, sizeof b[4]);
  strcpy(b[4].name, "B5");
  b[4].modal = md_parent;
  set_rigid(&b[5], "B6", 2, 0.05, 0.0, 0.1, 0.05);
  memset(&b[6], 0, sizeof b[6]);
  strcpy(b[6].name, "B7");
  b[6].modal = md_moving;
  set_hinge(&h[0], "H1", FMB_HINGE_FREE, "B0", "B1", 10);
  set_hinge(&h[1], "H2", FMB_HINGE_REVOLUTE, "B1", "B2", 11);
  v3_set(h[1].axis, 1, 2, -0.5);
  rpy(0.3, -0.4, 0.7, h[1].D0);
  v3_set(h[1].p, 0.5, 0.2, 0.1), v3_set(h[1].a, 0.1, 0.3, -0.2);
  set_hinge(&h[2], "H3", FMB_HINGE_PRISMATIC, "B2", "B3", 12);
  v3_set(h[2].axis, 0.3, -1, 0.4);
  rpy(-0.2, 0.5, 0.1, h[2].D0);
  v3_set(h[2].p, 0.2, 0, 0.3), v3_set(h[2].a, 0, 0.1, 0.2);
  set_hinge(&h[3], "H4", FMB_HINGE_PRISMATIC, "B3", "B4", 13);
  v3_set(h[3].axis, 0, 1, 1);
  rpy(0.1, 0.2, 0.3, h[3].D0);
  v3_set(h[3].p, 0.1, 0.2, 0);
  set_hinge(&h[4], "H5", FMB_HINGE_REVOLUTE, "B1", "B5", 14);
  v3_set(h[4].p, 0, 0, -0.5);
  set_hinge(&h[5], "H6", FMB_HINGE_PRISMATIC, "B5", "B6", 15);
  v3_copy(h[5].p, md_parent->attach_point);
  v3_set(h[5].axis, 1, 0.5, 0.2);
  rpy(0.4, 0.1, -0.3, h[5].D0);
  v3_set(h[5].a, 0.1, 0, 0.2);
  set_hinge(&h[6], "H7", FMB_HINGE_REVOLUTE, "B5", "B7", 16);
  v3_copy(h[6].p, md_parent->attach_point + 3);
  v3_set(h[6].axis, 0.2, 1, 0.3);
  rpy(-0.5, 0.3, 0.2, h[6].D0);
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "prismatic");
  sp.n_bodies = sp.n_hinges = 7, sp.bodies = b, sp.hinges = h;
  return fmb_model_compile(&sp, err);
}

static void test_kinematics(const fmb_model *m) {
  double wv, ww, wa;
  tk_check_recursions(m, 0.6, 0.7, &wv, &ww, &wa);
  fprintf(stderr,
          "prismatic: finite differences of the positions, worst rel. error v %.2e, "
          "omega %.2e, dV/dt %.2e\n",
          wv, ww, wa);
  CHECK(wv < 1e-8);
  CHECK(ww < 1e-8);
  CHECK(wa < 1e-7);
}

static void test_lagrange(const fmb_model *m) {
  const fmb_assembly_kind as[3] = {FMB_ASSEMBLY_JOURDAIN, FMB_ASSEMBLY_COMPOSITE,
                                   FMB_ASSEMBLY_ARTICULATED};
  for (int k = 0; k < 3; k++) {
    fmb_options o;
    fmb_options_default(&o);
    o.assembly = as[k];
    double r = lagrange_residual(m, &o, 4);
    fprintf(stderr, "prismatic, assembly %d: Lagrange residual %.2e\n", (int)as[k], r);
    CHECK(r < 1e-6);
  }
}

/* every path against the reference (Jourdain + Gauss), hinge forces on every coordinate */
static void test_paths(const fmb_model *m) {
  const fmb_assembly_kind as[5] = {FMB_ASSEMBLY_COMPOSITE, FMB_ASSEMBLY_COMPOSITE,
                                   FMB_ASSEMBLY_COMPOSITE, FMB_ASSEMBLY_JOURDAIN,
                                   FMB_ASSEMBLY_ARTICULATED};
  const fmb_solver_kind sv[5] = {FMB_SOLVER_GAUSS, FMB_SOLVER_CHOLESKY, FMB_SOLVER_TREE,
                                 FMB_SOLVER_TREE, FMB_SOLVER_GAUSS};
  int ns = m->nstate, ny = m->ny;
  double *s = calloc((size_t)ns, 8), *a = calloc((size_t)ns, 8), *b = calloc((size_t)ns, 8);
  double *tau = calloc((size_t)ny, 8), worst = 0;
  tau_in ti = {tau, ny};
  fmb_options o;
  fmb_options_default(&o);
  o.assembly = FMB_ASSEMBLY_JOURDAIN;
  fmb_data *dr = fmb_data_create(m, &o, NULL);
  fmb_data_set_input(dr, const_tau, &ti);
  for (int p = 0; p < 5; p++) {
    fmb_options_default(&o);
    o.assembly = as[p], o.solver = sv[p];
    fmb_data *d = fmb_data_create(m, &o, NULL);
    fmb_data_set_input(d, const_tau, &ti);
    for (int tr = 0; tr < 5; tr++) {
      tm_random_state(m, s, 0.8, 0.8);
      for (int i = 0; i < ny; i++)
        tau[i] = 5 * tm_rand();
      fmb_error err;
      CHECK(fmb_forward(m, dr, 0, s, a, &err) == FMB_OK);
      CHECK(fmb_forward(m, d, 0, s, b, &err) == FMB_OK);
      double sc = 0, wp = 0;
      for (int i = 0; i < ny; i++)
        sc = fmax(sc, fabs(a[ny + i]));
      for (int i = 0; i < ny; i++)
        wp = fmax(wp, fabs(a[ny + i] - b[ny + i]) / sc);
      worst = fmax(worst, wp);
    }
    fmb_data_free(d);
  }
  fprintf(stderr, "prismatic: all paths vs reference %.2e\n", worst);
  CHECK(worst < 1e-10);
  free(s), free(a), free(b), free(tau);
  fmb_data_free(dr);
}

/* no input: momentum and angular momentum constant to the integrator's error, which falls at
 * its order (Gill, 4) when the step is halved */
static void test_momentum(const fmb_model *m) {
  double drift[2] = {0, 0};
  for (int pass = 0; pass < 2; pass++) {
    double h = pass ? 0.0025 : 0.005;
    fmb_data *d = fmb_data_create(m, NULL, NULL);
    fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, m->nstate);
    double *s = fmb_data_state(d);
    for (int i = 0; i < m->ny; i++)
      s[i] = 0.3 * cos(2.0 + i), s[m->ny + i] = 0.3 * sin(1.0 + i);
    fmb_outputs o0, o;
    fmb_error err;
    fmb_outputs_eval(m, d, &o0, &err);
    double worst = 0;
    for (int k = 0; k < (int)lround(3.0 / h); k++) {
      if (fmb_step(m, d, st, h, &err) != FMB_OK) {
        CHECK(0);
        break;
      }
      fmb_outputs_eval(m, d, &o, &err);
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
          "prismatic: momentum drift over 3 s %.2e (dt 0.005), %.2e (dt 0.0025), ratio %.1f\n",
          drift[0], drift[1], drift[0] / drift[1]);
  CHECK(drift[1] < 1e-8);
  CHECK(drift[0] / drift[1] > 12);
}

/* H3 written out: A_3 = A_2 D0, r_3 = r_2 + A_2 p + A_3 u s + A_3 a, and the slide leaves the
 * orientation alone */
static void test_prismatic_geometry(const fmb_model *m) {
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  double *s = fmb_data_state(d), *ds = calloc((size_t)m->nstate, 8), worst = 0;
  const fmbi_hinge *h = &m->hinge[2];
  CHECK(h->type == FMB_HINGE_PRISMATIC && !strcmp(h->name, "H3") && h->parent == 1);
  double n = sqrt(0.09 + 1 + 0.16), u[3] = {0.3 / n, -1 / n, 0.4 / n};
  for (int tr = 0; tr < 4; tr++) {
    tm_random_state(m, s, 0.8, 0.8);
    fmb_error err;
    CHECK(fmb_forward(m, d, 0, s, ds, &err) == FMB_OK);
    const double *A2 = d->A + 9, *r2 = d->r + 3, *A3 = d->A + 18, *r3 = d->r + 6;
    double A[9], Ap[3], Au[3], Aa[3], q = s[h->qoff];
    m3_mul(A, A2, h->D0);
    m3_mulv(Ap, A2, h->p);
    m3_mulv(Au, A, u);
    m3_mulv(Aa, A, h->a);
    for (int k = 0; k < 9; k++)
      worst = fmax(worst, fabs(A[k] - A3[k]));
    for (int k = 0; k < 3; k++)
      worst = fmax(worst, fabs(r2[k] + Ap[k] + Au[k] * q + Aa[k] - r3[k]));
    /* omega_3 = omega_2 */
    for (int k = 3; k < 6; k++)
      worst = fmax(worst, fabs(d->V[m->body[2].voff + k] - d->V[m->body[1].voff + k]));
  }
  fprintf(stderr, "prismatic: H3 against its formulas %.2e\n", worst);
  CHECK(worst < 1e-14);
  free(ds);
  fmb_data_free(d);
}

/* Rot(u, t) = E + sin t u~ + (1 - cos t) u~^2 */
static void axis_rotation(const double u[3], double t, double R[9]) {
  double K[9] = {0, -u[2], u[1], u[2], 0, -u[0], -u[1], u[0], 0}, K2[9];
  m3_mul(K2, K, K);
  for (int k = 0; k < 9; k++)
    R[k] = (k % 4 == 0 ? 1.0 : 0.0) + sin(t) * K[k] + (1 - cos(t)) * K2[k];
}

/* A two-body model: a free base B1 and B2 on H2. axis NULL: the hinge frame form, axis z with
 * D0 R, a = R^T a, the inertia and centroid of B2 in the frame R (R e_z = u). */
static fmb_model *pair_model(const double *axis, const double R[9]) {
  fmb_body_spec b[2];
  fmb_hinge_spec h[2];
  set_rigid(&b[0], "B1", 30, 1.0, 0.1, -0.05, 0.2);
  set_rigid(&b[1], "B2", 4, 0.3, 0.1, 0.2, -0.15);
  set_hinge(&h[0], "H1", FMB_HINGE_FREE, "B0", "B1", 1);
  set_hinge(&h[1], "H2", FMB_HINGE_REVOLUTE, "B1", "B2", 2);
  rpy(0.3, -0.4, 0.7, h[1].D0);
  v3_set(h[1].p, 0.5, 0.2, 0.1), v3_set(h[1].a, 0.1, 0.3, -0.2);
  if (axis) {
    v3_copy(h[1].axis, axis);
  } else {
    double D[9], a[3], c[3], IR[9];
    m3_mul(D, h[1].D0, R);
    memcpy(h[1].D0, D, sizeof D);
    m3_tmulv(a, R, h[1].a);
    v3_copy(h[1].a, a);
    m3_tmulv(c, R, b[1].com);
    v3_copy(b[1].com, c);
    m3_mul(IR, b[1].inertia, R);
    for (int r = 0; r < 3; r++) /* R^T I R */
      for (int k = 0; k < 3; k++)
        b[1].inertia[3 * r + k] = R[r] * IR[k] + R[3 + r] * IR[3 + k] + R[6 + r] * IR[6 + k];
  }
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "axis");
  sp.n_bodies = sp.n_hinges = 2, sp.bodies = b, sp.hinges = h;
  fmb_error err;
  fmb_model *m = fmb_model_compile(&sp, &err);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  return m;
}

/* A general-axis revolute hinge is the axis-z hinge of its hinge frame: the same ÿ, the same
 * origin, A_0j = A_H R^T; and the child's pose is the link frame: A_0j = A_0i D0 Rot(u, q). */
static void test_axis_is_hinge_frame(void) {
  double n = sqrt(1 + 4 + 0.25), u[3] = {1 / n, 2 / n, -0.5 / n};
  /* R: any rotation with R e_z = u (columns x, y, u), not the compiler's choice */
  double x[3] = {1, 0, 0}, y[3], R[9];
  double ux = v3_dot(x, u);
  for (int k = 0; k < 3; k++)
    x[k] -= ux * u[k];
  double nx = sqrt(v3_dot(x, x));
  for (int k = 0; k < 3; k++)
    x[k] /= nx;
  v3_cross(y, u, x);
  for (int r = 0; r < 3; r++)
    R[3 * r] = x[r], R[3 * r + 1] = y[r], R[3 * r + 2] = u[r];
  double axis[3] = {1, 2, -0.5};
  fmb_model *ma = pair_model(axis, R), *mb = pair_model(NULL, R);
  CHECK(ma && mb);
  if (!ma || !mb)
    return;
  CHECK(!ma->hinge[1].axis_z && mb->hinge[1].axis_z);
  fmb_data *da = fmb_data_create(ma, NULL, NULL), *db = fmb_data_create(mb, NULL, NULL);
  int ns = ma->nstate, ny = ma->ny;
  double *s = calloc((size_t)ns, 8), *xa = calloc((size_t)ns, 8), *xb = calloc((size_t)ns, 8);
  double wacc = 0, wpose = 0, wlink = 0;
  for (int tr = 0; tr < 6; tr++) {
    tm_random_state(ma, s, 1.0, 1.0);
    fmb_error err;
    CHECK(fmb_forward(ma, da, 0, s, xa, &err) == FMB_OK);
    CHECK(fmb_forward(mb, db, 0, s, xb, &err) == FMB_OK);
    double sc = 0;
    for (int i = 0; i < ny; i++)
      sc = fmax(sc, fabs(xa[ny + i]));
    for (int i = 0; i < ny; i++)
      wacc = fmax(wacc, fabs(xa[ny + i] - xb[ny + i]) / sc);
    double AbRt[9], rot[9], AD[9], link[9];
    m3_mul_bt(AbRt, db->A + 9, R);
    for (int k = 0; k < 9; k++)
      wpose = fmax(wpose, fabs(AbRt[k] - da->A[9 + k]));
    for (int k = 0; k < 3; k++)
      wpose = fmax(wpose, fabs(da->r[3 + k] - db->r[3 + k]));
    axis_rotation(u, s[ma->hinge[1].qoff], rot);
    m3_mul(AD, da->A, ma->hinge[1].D0);
    m3_mul(link, AD, rot);
    for (int k = 0; k < 9; k++)
      wlink = fmax(wlink, fabs(link[k] - da->A[9 + k]));
  }
  fprintf(stderr,
          "general axis: vs the axis-z hinge frame: ydd %.2e, pose %.2e; A_0j vs A_0i D0 "
          "Rot(u, q) %.2e\n",
          wacc, wpose, wlink);
  CHECK(wacc < 1e-12);
  CHECK(wpose < 1e-14);
  CHECK(wlink < 1e-14);
  free(s), free(xa), free(xb);
  fmb_data_free(da), fmb_data_free(db);
  fmb_model_free(ma), fmb_model_free(mb);
}

int main(void) {
  md_clamped = link_modes(20, 2, 1.0, 0, 0);
  md_parent = link_modes(30, 3, 2.0, 2, 0);
  md_moving = link_modes(25, 2, 1.5, 0, 1);
  fmb_error err;
  fmb_model *m = build(&err, 0);
  CHECK(m != NULL);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  } else {
    CHECK(fmb_model_ny(m) == 6 + 1 + 1 + (1 + 2) + (1 + 3) + 1 + (1 + 2));
    CHECK(!strcmp(fmb_model_coord_name(m, m->hinge[2].yoff), "s3"));
    RUN_CASE(test_kinematics(m));
    RUN_CASE(test_lagrange(m));
    RUN_CASE(test_paths(m));
    RUN_CASE(test_momentum(m));
    RUN_CASE(test_prismatic_geometry(m));
    fmb_model_free(m);
  }
  RUN_CASE(test_axis_is_hinge_frame());
  /* a prismatic hinge to a flexible child whose modes move the hinge point is refused */
  m = build(&err, 1);
  CHECK(m == NULL);
  CHECK(err.status == FMB_ERR_INPUT && strcmp(err.where, "H4") == 0 && err.line == 13);
  CHECK(strstr(err.msg, "prismatic") != NULL && strstr(err.msg, "B4") != NULL);
  fmb_model_free(m);
  fmb_modal_free(md_clamped);
  fmb_modal_free(md_parent);
  fmb_modal_free(md_moving);
  TEST_MAIN_END();
}
