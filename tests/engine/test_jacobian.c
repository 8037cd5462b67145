/* Point, body and centroid Jacobians (src/engine/jacobian.c) and the point and end-effector
 * evaluations (src/engine/outputs.c) on the shipped models, Euler and quaternion bases, rigid
 * and flexible bodies: columns against central differences of the positions and of the
 * rotations (testjacobian.h), J ẏ against the velocities, the centroid Jacobians against the
 * momentum of the outputs, the end-effector against the outputs' ee_* and its velocity against
 * a time difference, and the refusals (a body out of range, another model's data, the
 * Euler-angle singularity, a model without an end-effector). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/model_internal.h"
#include "flexmb/files.h"
#include "testjacobian.h"
#include "testmodels.h"
#include "testutil.h"

static const char *models[] = {"models/post_impact_flex.yaml", "models/post_impact_rigid.yaml",
                               "models/pre_impact_flex.yaml", "models/krb_beam.yaml",
                               "models/examples/own_spacecraft.yaml"};
#define NMODELS ((int)(sizeof models / sizeof models[0]))

/* a shipped model with every free hinge in the given attitude */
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

static tj_result worst_all; /* over every model, for the report line */

/* 1. every body, a random point on it, three random states: differences and velocities */
static void test_point(const char *rel, fmb_attitude att) {
  fmb_model *m = load_as(rel, att);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL), *d2 = fmb_data_create(m, NULL, NULL);
  int ns = fmb_model_nstate(m), nflex = 0;
  double *state = calloc((size_t)ns, sizeof(double));
  tj_result w = {0, 0, 0};
  for (int tr = 0; tr < 3; tr++) {
    tj_random_state(m, state, 0.7, 0.5);
    for (int b = 0; b < fmb_model_nbody(m); b++) {
      double pt[3] = {tm_rand(), tm_rand(), tm_rand()};
      tj_result r = tj_check_point(m, d, d2, state, b, pt, 1e-6);
      tj_worst(&w, &r);
      nflex += tr == 0 && fmb_model_body_nmodes(m, b) > 0;
    }
  }
  fprintf(stderr,
          "%s (%s, %d flexible bodies): worst rel. error position %.2e, rotation %.2e, "
          "J ydot %.2e\n",
          rel, att == FMB_ATTITUDE_QUATERNION ? "quaternion" : "Euler", nflex, w.pos, w.rot, w.vel);
  CHECK(w.pos < 1e-8);
  CHECK(w.rot < 1e-8);
  CHECK(w.vel < 1e-12);
  tj_worst(&worst_all, &w);
  free(state);
  fmb_data_free(d), fmb_data_free(d2);
  fmb_model_free(m);
}

/* 2. the body origin is the point 0; the centroid's Jacobian gives the momentum of the outputs
 * (sum m_b J_com,b ẏ = p, exact for flexible bodies, whose centroid moves with the modes) */
static void test_body_and_com(const char *rel, fmb_attitude att) {
  fmb_model *m = load_as(rel, att);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  int ny = fmb_model_ny(m), nq = fmb_model_nq(m), n = fmb_model_nbody(m);
  double *jp = calloc(3 * (size_t)ny, sizeof(double)), *jr = calloc(3 * (size_t)ny, sizeof(double));
  double *jp0 = calloc(3 * (size_t)ny, sizeof(double)), *jr0 = calloc(3 * (size_t)ny, 8);
  tj_random_state(m, fmb_data_state(d), 0.7, 0.5);
  const double *yd = fmb_data_state(d) + nq;
  fmb_error err;
  double p[3] = {0, 0, 0}, scale = 0, zero[3] = {0, 0, 0};
  int same = 1;
  for (int b = 0; b < n; b++) {
    CHECK(fmb_jacobian_body(m, d, b, jp, jr, &err) == FMB_OK);
    CHECK(fmb_jacobian_point(m, d, b, zero, jp0, jr0, &err) == FMB_OK);
    same &= !memcmp(jp, jp0, sizeof(double) * 3 * (size_t)ny) &&
            !memcmp(jr, jr0, sizeof(double) * 3 * (size_t)ny);
    CHECK(fmb_jacobian_point(m, d, b, NULL, jp0, NULL, &err) == FMB_OK); /* NULL: the origin */
    same &= !memcmp(jp, jp0, sizeof(double) * 3 * (size_t)ny);
    CHECK(fmb_jacobian_com(m, d, b, jp, NULL, &err) == FMB_OK);
    double mb = fmb_model_body_mass(m, b);
    for (int r = 0; r < 3; r++) {
      double v = 0;
      for (int i = 0; i < ny; i++)
        v += jp[r * ny + i] * yd[i];
      p[r] += mb * v;
      scale += fabs(mb * v);
    }
  }
  CHECK(same);
  fmb_outputs out;
  CHECK(fmb_outputs_eval(m, d, &out, &err) == FMB_OK);
  double e = 0;
  for (int r = 0; r < 3; r++)
    e = fmax(e, fabs(p[r] - out.momentum[r]) / scale);
  fprintf(stderr, "%s: momentum from the centroid Jacobians, rel. error %.2e\n", rel, e);
  CHECK(e < 1e-12);
  free(jp), free(jr), free(jp0), free(jr0);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* 3. the centroid Jacobian of a flexible body against differences of c = r + A (S0 + Psi a)/m */
static void test_com_flexible(void) {
  fmb_model *m = load_as("models/post_impact_flex.yaml", FMB_ATTITUDE_QUATERNION);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL), *d2 = fmb_data_create(m, NULL, NULL);
  int ny = m->ny, ns = m->nstate, b = 0;
  while (b < m->n && m->body[b].nmodes == 0)
    b++;
  CHECK(b < m->n);
  double *jp = calloc(3 * (size_t)ny, 8), *s = calloc((size_t)ns, 8), *s0 = calloc((size_t)ns, 8);
  tj_random_state(m, s0, 0.7, 0.5);
  memcpy(d->state, s0, sizeof(double) * (size_t)ns);
  fmb_error err;
  CHECK(fmb_jacobian_com(m, d, b, jp, NULL, &err) == FMB_OK);
  const fmbi_body *bd = &m->body[b];
  double worst = 0, jmax = 0, h = 1e-6, modal = 0;
  for (int i = 0; i < 3 * ny; i++)
    jmax = fmax(jmax, fabs(jp[i]));
  for (int iy = 0; iy < ny; iy++) {
    double c[2][3];
    for (int sg = 0; sg < 2; sg++) {
      memcpy(s, s0, sizeof(double) * (size_t)ns);
      tj_perturb(m, s, iy, sg ? -h : h);
      memcpy(d2->state, s, sizeof(double) * (size_t)ns);
      double pos[3], R[9], cl[3];
      const double zero[3] = {0, 0, 0};
      CHECK(fmb_data_point_eval(m, d2, b, zero, pos, R, NULL, NULL, &err) == FMB_OK);
      const double *a = s + m->hinge[b].qoff + m->hinge[b].npos;
      for (int r = 0; r < 3; r++) {
        cl[r] = bd->S0[r];
        for (int k = 0; k < bd->nmodes; k++)
          cl[r] += bd->Psi[r * bd->nmodes + k] * a[k];
        cl[r] /= bd->mass;
      }
      for (int r = 0; r < 3; r++)
        c[sg][r] = pos[r] + R[3 * r] * cl[0] + R[3 * r + 1] * cl[1] + R[3 * r + 2] * cl[2];
    }
    for (int r = 0; r < 3; r++) {
      worst = fmax(worst, fabs(jp[r * ny + iy] - (c[0][r] - c[1][r]) / (2 * h)) / jmax);
      if (iy >= m->hinge[b].yoff + m->hinge[b].nq && iy < m->hinge[b].yoff + m->hinge[b].ny)
        modal = fmax(modal, fabs(jp[r * ny + iy]));
    }
  }
  fprintf(stderr, "flexible centroid (%s): worst rel. error %.2e, largest modal column %.2e\n",
          m->body[b].name, worst, modal);
  CHECK(worst < 1e-8);
  CHECK(modal > 1e-6); /* the modes move the centroid */
  free(jp), free(s), free(s0);
  fmb_data_free(d), fmb_data_free(d2);
  fmb_model_free(m);
}

/* 4. the end-effector: the outputs' ee_*, its velocity against J ẏ and a time difference */
static void test_end_effector(void) {
  fmb_model *m = load_as("models/post_impact_flex.yaml", FMB_ATTITUDE_QUATERNION);
  if (!m)
    return;
  int eb = fmb_model_ee_body(m), ny = m->ny, nq = m->nq, ns = m->nstate;
  double off[3];
  CHECK(eb == fmb_model_find_body(m, "B10"));
  CHECK(fmb_model_ee_offset(m, off) == 1 && off[0] == 0 && off[1] == 0 && off[2] == 0.44);
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  tj_random_state(m, d->state, 0.7, 0.5);
  fmb_error err;
  double pos[3], R[9], v[3], w[3], e[3];
  CHECK(fmb_data_ee_eval(m, d, pos, R, v, w, &err) == FMB_OK);
  fmb_outputs out;
  CHECK(fmb_outputs_eval(m, d, &out, &err) == FMB_OK);
  fmb_matrix_to_euler_xyz(R, e);
  for (int k = 0; k < 3; k++) {
    CHECK(pos[k] == out.ee_pos[k]);
    CHECK(e[k] == out.ee_euler[k]);
  }
  /* J ẏ */
  double *jp = calloc(3 * (size_t)ny, 8), *jr = calloc(3 * (size_t)ny, 8);
  CHECK(fmb_jacobian_point(m, d, eb, off, jp, jr, &err) == FMB_OK);
  double ev = 0, sc = 0;
  for (int r = 0; r < 3; r++) {
    double jv = 0, jw = 0;
    for (int i = 0; i < ny; i++)
      jv += jp[r * ny + i] * d->state[nq + i], jw += jr[r * ny + i] * d->state[nq + i];
    ev = fmax(ev, fmax(fabs(jv - v[r]), fabs(jw - w[r])));
    sc = fmax(sc, fmax(fabs(v[r]), fabs(w[r])));
  }
  /* a time difference along the position rates */
  double *s0 = malloc(sizeof(double) * (size_t)ns), *ds = malloc(sizeof(double) * (size_t)ns);
  memcpy(s0, d->state, sizeof(double) * (size_t)ns);
  CHECK(fmb_forward(m, d, 0, s0, ds, &err) == FMB_OK);
  double h = 1e-6, pp[3], pm[3], et = 0;
  for (int i = 0; i < nq; i++)
    d->state[i] = s0[i] + h * ds[i];
  CHECK(fmb_data_ee_eval(m, d, pp, NULL, NULL, NULL, &err) == FMB_OK);
  for (int i = 0; i < nq; i++)
    d->state[i] = s0[i] - h * ds[i];
  CHECK(fmb_data_ee_eval(m, d, pm, NULL, NULL, NULL, &err) == FMB_OK);
  for (int r = 0; r < 3; r++)
    et = fmax(et, fabs((pp[r] - pm[r]) / (2 * h) - v[r]) / sc);
  fprintf(stderr, "end-effector velocity: J ydot rel. error %.2e, time difference %.2e\n", ev / sc,
          et);
  CHECK(ev / sc < 1e-12);
  CHECK(et < 1e-8);
  free(jp), free(jr), free(s0), free(ds);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* 6. from an input callback of the data being stepped: the Jacobian, the point's velocity and
 * the outputs of the callback's state, and the evaluation it runs in undisturbed (the same
 * steps as with them taken on a second data at that state) */
typedef struct {
  const fmb_model *m;
  fmb_data *self, *other; /* other NULL: the Jacobian on self */
  fmb_data *fresh;        /* a data of its own, for the outputs at the callback's state */
  int body, ny, nq;
  double *jp, *jr;
  double worst; /* largest difference self vs a fresh evaluation at the callback's state */
} jt_ctx;

static int jt_input(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)wrench;
  jt_ctx *c = user;
  const double off[3] = {0.1, 0.2, 0.3}, F[3] = {3.0, -2.0, 1.0}, T[3] = {0.5, 0.25, -1.0};
  size_t ns = (size_t)fmb_model_nstate(c->m);
  fmb_data *d = c->other ? c->other : c->self;
  if (c->other)
    memcpy(fmb_data_state(c->other), state, sizeof(double) * ns);
  if (fmb_jacobian_point(c->m, d, c->body, off, c->jp, c->jr, NULL) != FMB_OK)
    return 1;
  double v[3];
  if (fmb_data_point_eval(c->m, d, c->body, off, NULL, NULL, v, NULL, NULL) != FMB_OK)
    return 1;
  for (int r = 0; r < 3; r++) { /* v = J ẏ of the callback's state */
    double jv = 0;
    for (int i = 0; i < c->ny; i++)
      jv += c->jp[r * c->ny + i] * state[c->nq + i];
    c->worst = fmax(c->worst, fabs(jv - v[r]));
  }
  fmb_outputs o1, o2; /* the outputs of the callback's state */
  memcpy(fmb_data_state(c->fresh), state, sizeof(double) * ns);
  if (fmb_outputs_eval(c->m, d, &o1, NULL) != FMB_OK ||
      fmb_outputs_eval(c->m, c->fresh, &o2, NULL) != FMB_OK)
    return 1;
  c->worst = fmax(c->worst, fabs(o1.energy_kinetic - o2.energy_kinetic));
  for (int r = 0; r < 3; r++)
    c->worst =
        fmax(c->worst, fmax(fabs(o1.angmom[r] - o2.angmom[r]), fabs(o1.ee_pos[r] - o2.ee_pos[r])));
  for (int i = 0; i < c->ny; i++) /* tau = J^T F + J_w^T T */
    for (int r = 0; r < 3; r++)
      tau[i] += c->jp[r * c->ny + i] * F[r] + c->jr[r * c->ny + i] * T[r];
  return 0;
}

static void test_from_callback(void) {
  fmb_model *m = load_as("models/post_impact_flex.yaml", FMB_ATTITUDE_QUATERNION);
  if (!m)
    return;
  int ns = m->nstate, ny = m->ny;
  fmb_data *a = fmb_data_create(m, NULL, NULL), *b = fmb_data_create(m, NULL, NULL);
  fmb_data *o = fmb_data_create(m, NULL, NULL), *f = fmb_data_create(m, NULL, NULL);
  jt_ctx ca;
  memset(&ca, 0, sizeof ca);
  ca.m = m, ca.self = a, ca.fresh = f, ca.body = fmb_model_ee_body(m), ca.ny = ny, ca.nq = m->nq;
  jt_ctx cb = ca;
  cb.self = b, cb.other = o;
  ca.jp = calloc(3 * (size_t)ny, 8), ca.jr = calloc(3 * (size_t)ny, 8);
  cb.jp = calloc(3 * (size_t)ny, 8), cb.jr = calloc(3 * (size_t)ny, 8);
  tj_random_state(m, a->state, 0.3, 0.3);
  memcpy(b->state, a->state, sizeof(double) * (size_t)ns);
  fmb_data_set_input(a, jt_input, &ca);
  fmb_data_set_input(b, jt_input, &cb);
  fmb_stepper *s = fmb_stepper_create_with(FMB_METHOD_GILL, ns, NULL, NULL);
  fmb_error err;
  for (int k = 0; k < 20; k++) {
    CHECK(fmb_step(m, a, s, 1e-3, &err) == FMB_OK);
    CHECK(fmb_step(m, b, s, 1e-3, &err) == FMB_OK);
  }
  CHECK(!memcmp(a->state, b->state, sizeof(double) * (size_t)ns));
  fprintf(stderr, "from a callback: worst difference %.2e, state after 20 steps %s\n", ca.worst,
          memcmp(a->state, b->state, sizeof(double) * (size_t)ns) ? "differs" : "identical");
  CHECK(ca.worst < 1e-12 && cb.worst < 1e-12);
  fmb_stepper_free(s);
  free(ca.jp), free(ca.jr), free(cb.jp), free(cb.jr);
  fmb_data_free(a), fmb_data_free(b), fmb_data_free(o), fmb_data_free(f);
  fmb_model_free(m);
}

/* 5. refusals */
static void test_refusals(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml"), *m2 = tm_load("models/krb_beam.yaml");
  if (!m || !m2)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL), *d2 = fmb_data_create(m2, NULL, NULL);
  int ny = m->ny;
  double *jp = calloc(3 * (size_t)ny, 8), *jr = calloc(3 * (size_t)ny, 8), pt[3] = {0, 0, 0};
  fmb_error err;
  int bad[3] = {-1, m->n, fmb_model_find_body(m, "no such body")};
  for (int k = 0; k < 3; k++) {
    CHECK(fmb_jacobian_point(m, d, bad[k], pt, jp, jr, &err) == FMB_ERR_INPUT);
    CHECK(strstr(err.msg, "out of range") != NULL);
    CHECK(fmb_jacobian_body(m, d, bad[k], jp, jr, &err) == FMB_ERR_INPUT);
    CHECK(fmb_jacobian_com(m, d, bad[k], jp, jr, &err) == FMB_ERR_INPUT);
    CHECK(fmb_data_point_eval(m, d, bad[k], pt, pt, NULL, NULL, NULL, &err) == FMB_ERR_INPUT);
  }
  CHECK(fmb_jacobian_point(m2, d, 0, pt, jp, jr, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "was created for model") != NULL);
  /* the Euler-angle singularity of the base */
  d->state[m->hinge[0].qoff + 4] = M_PI / 2;
  CHECK(fmb_jacobian_point(m, d, 1, pt, jp, jr, &err) == FMB_ERR_NUMERIC);
  CHECK(strstr(err.msg, "Euler-angle singularity") != NULL);
  /* no end-effector */
  double off[3] = {1, 1, 1};
  CHECK(fmb_model_ee_body(m2) == -1);
  CHECK(fmb_model_ee_offset(m2, off) == 0 && off[0] == 0 && off[1] == 0 && off[2] == 0);
  CHECK(fmb_data_ee_eval(m2, d2, pt, NULL, NULL, NULL, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "no end-effector") != NULL);
  free(jp), free(jr);
  fmb_data_free(d), fmb_data_free(d2);
  fmb_model_free(m), fmb_model_free(m2);
}

int main(void) {
  for (int k = 0; k < NMODELS; k++) {
    RUN_CASE(test_point(models[k], FMB_ATTITUDE_EULER));
    RUN_CASE(test_point(models[k], FMB_ATTITUDE_QUATERNION));
    RUN_CASE(test_body_and_com(models[k], FMB_ATTITUDE_QUATERNION));
  }
  fprintf(stderr, "all models: worst rel. error position %.2e, rotation %.2e, J ydot %.2e\n",
          worst_all.pos, worst_all.rot, worst_all.vel);
  RUN_CASE(test_com_flexible());
  RUN_CASE(test_end_effector());
  RUN_CASE(test_refusals());
  RUN_CASE(test_from_callback());
  TEST_MAIN_END();
}
