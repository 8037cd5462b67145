/* URDF files (src/io/urdf_read.c and its parts) through the model reader: every mapping of
 * tests/data/urdf/arm.urdf against values computed here by hand (rpy matrices multiplied out,
 * R I R^T, the composite of a welded pair by the parallel-axis theorem), and every construct
 * the reader refuses, each with its file, line and message. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "engine/model_internal.h"
#include "flexmb/files.h"
#include "util/names.h"
#include "testutil.h"

#define URDF(name) FLEXMB_TEST_DATA "/urdf/" name

static void rx(double a, double R[9]) {
  double M[9] = {1, 0, 0, 0, cos(a), -sin(a), 0, sin(a), cos(a)};
  memcpy(R, M, sizeof M);
}
static void ry(double a, double R[9]) {
  double M[9] = {cos(a), 0, sin(a), 0, 1, 0, -sin(a), 0, cos(a)};
  memcpy(R, M, sizeof M);
}
static void rz(double a, double R[9]) {
  double M[9] = {cos(a), -sin(a), 0, sin(a), cos(a), 0, 0, 0, 1};
  memcpy(R, M, sizeof M);
}
static void mul(const double *A, const double *B, double *C) {
  double T[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  memcpy(C, T, sizeof T);
}
static void mulv(const double *A, const double *x, double *y) {
  double t[3];
  for (int i = 0; i < 3; i++)
    t[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
  memcpy(y, t, sizeof t);
}
/* R(rpy) = Rz(yaw) Ry(pitch) Rx(roll), as three products */
static void rpy(double r, double p, double y, double R[9]) {
  double X[9], Y[9], Z[9];
  rx(r, X), ry(p, Y), rz(y, Z);
  mul(Y, X, R);
  mul(Z, R, R);
}
/* R I R^T */
static void rotate_inertia(const double *R, const double *I, double *out) {
  double RT[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      RT[3 * i + j] = R[3 * j + i];
  mul(R, I, out);
  mul(out, RT, out);
}
static void check_mat(const double *A, const double *B, double tol) {
  for (int k = 0; k < 9; k++)
    CHECK_NEAR(A[k], B[k], tol);
}
static const fmb_body_spec *body(const fmb_model_spec *s, const char *n) {
  for (int i = 0; i < s->n_bodies; i++)
    if (!strcmp(s->bodies[i].name, n))
      return &s->bodies[i];
  return NULL;
}
static const fmb_hinge_spec *hinge(const fmb_model_spec *s, const char *n) {
  for (int i = 0; i < s->n_hinges; i++)
    if (!strcmp(s->hinges[i].name, n))
      return &s->hinges[i];
  return NULL;
}

/* link -> body: mass, com, R I R^T; a link without <inertial> is massless */
static void test_links(void) {
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(URDF("arm_model.yaml"), &e);
  CHECK(s != NULL);
  if (!s)
    return;
  CHECK(s->n_bodies == 5 && s->n_hinges == 5);
  const fmb_body_spec *b = body(s, "base_link");
  CHECK(b && b->mass == 0 && b->inertia[0] == 0 && b->src == 1 && b->line == 7);
  b = body(s, "link1");
  CHECK(b && b->mass == 2.0 && b->com[2] == 0.25 && b->inertia[0] == 0.05 && b->inertia[8] == 0.01);
  b = body(s, "flange");
  double R[9], I0[9] = {0.002, 0.0001, 0, 0.0001, 0.003, 0.0002, 0, 0.0002, 0.004}, I[9];
  rx(0.3, R);
  rotate_inertia(R, I0, I);
  CHECK(b && b->mass == 0.5 && b->com[0] == 0.1);
  if (b)
    check_mat(b->inertia, I, 1e-15);
  b = body(s, "link2");
  double I2[9] = {0.01, 0.001, -0.002, 0.001, 0.04, 0.0005, -0.002, 0.0005, 0.035};
  rpy(0.1, 0.2, 0.3, R);
  rotate_inertia(R, I2, I);
  CHECK(b && b->mass == 1.5 && b->com[1] == 0.01 && b->mass_line == 38 && b->inertia_line == 39);
  if (b)
    check_mat(b->inertia, I, 1e-15);
  CHECK(!strcmp(s->sources[0], URDF("arm.urdf")) && s->n_sources == 1);
  fmb_model_spec_free(s);
}

/* joint -> hinge: type, p, D0 = R(rpy), axis normalized, damping, limits, effort; the weld */
static void test_joints(void) {
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(URDF("arm_model.yaml"), &e);
  CHECK(s != NULL);
  if (!s)
    return;
  double R[9];
  const fmb_hinge_spec *h = hinge(s, "base_link"); /* the root's weld, at the entry's line */
  rz(0.3, R);
  CHECK(h && h->type == FMB_HINGE_FIXED && !strcmp(h->parent, "B0") && h->src == 0 &&
        h->line == 5 && h->p[0] == 0.9 && h->p[1] == 1.1);
  if (h)
    check_mat(h->D0, R, 1e-15);
  h = hinge(s, "shoulder");
  rz(0.5, R);
  CHECK(h && h->type == FMB_HINGE_REVOLUTE && !strcmp(h->parent, "base_link") &&
        !strcmp(h->child, "link1") && h->p[2] == 0.1 && h->axis[2] == 1 && h->damping == 0.3 &&
        h->has_limits && h->lower == -2.5 && h->upper == 2.5 && h->effort == 40 &&
        !strcmp(h->coord[0], "shoulder") && h->src == 1);
  if (h)
    check_mat(h->D0, R, 1e-15);
  h = hinge(s, "elbow");
  rpy(0.2, -0.1, 0.3, R);
  CHECK(h && h->type == FMB_HINGE_REVOLUTE && h->axis[0] == 0 &&
        fabs(h->axis[1] - sqrt(0.5)) < 1e-15 && fabs(h->axis[2] - sqrt(0.5)) < 1e-15 &&
        h->has_limits && h->lower == -1 && h->upper == 1.5 && h->effort == 20 && h->damping == 0);
  if (h)
    check_mat(h->D0, R, 1e-15);
  h = hinge(s, "wrist"); /* continuous: the effort, no position limits */
  CHECK(h && h->type == FMB_HINGE_REVOLUTE && h->axis[0] == 1 && !h->has_limits && h->effort == 5 &&
        h->p[0] == 0.4);
  h = hinge(s, "flange_weld");
  ry(0.4, R);
  CHECK(h && h->type == FMB_HINGE_FIXED && h->p[2] == 0.5);
  if (h)
    check_mat(h->D0, R, 1e-15);
  CHECK(s->n_warnings == 2);
  if (s->n_warnings == 2) {
    CHECK(s->warnings[0].line == 57 && strstr(s->warnings[0].msg, "friction 0.1 ignored"));
    CHECK(strstr(s->warnings[1].msg, "3 elements without dynamics ignored") &&
          strstr(s->warnings[1].msg, "1 <gazebo>") &&
          strstr(s->warnings[1].msg, "1 <transmission>") &&
          strstr(s->warnings[1].msg, "1 <safety_controller>"));
  }
  fmb_model_spec_free(s);
}

/* <visual>/<collision> -> geoms in the link frame; materials by name and inline */
static void test_geometry(void) {
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(URDF("arm_model.yaml"), &e);
  CHECK(s && s->n_geoms == 6);
  if (!s || s->n_geoms != 6) {
    fmb_model_spec_free(s);
    return;
  }
  const fmb_geom *g = s->geoms;
  CHECK(g[0].kind == FMB_GEOM_BOX && !strcmp(g[0].body, "base_link") && g[0].pos[0] == 0.1 &&
        g[0].size[2] == 0.05 && !g[0].collision);
  CHECK(g[1].kind == FMB_GEOM_CYLINDER && g[1].size[0] == 0.05 && g[1].size[1] == 0.5 &&
        g[1].rgba[2] == 1 && g[1].rgba[3] == 1 && g[1].rgba[0] == 0 && g[1].pos[2] == 0.25);
  CHECK(g[2].kind == FMB_GEOM_CYLINDER && g[2].collision && g[2].rgba[3] == 0);
  CHECK(g[3].kind == FMB_GEOM_BOX && !strcmp(g[3].body, "flange") && g[3].rgba[0] == 1);
  double R[9];
  ry(M_PI / 2, R);
  CHECK(g[4].kind == FMB_GEOM_MESH && !strcmp(g[4].mesh, "package://arm/meshes/link2.stl") &&
        g[4].size[0] == 0.001 && !strcmp(g[4].file, URDF("arm.urdf")));
  check_mat(g[4].R, R, 1e-15);
  CHECK(g[5].kind == FMB_GEOM_SPHERE && g[5].collision && g[5].size[0] == 0.06);
  fmb_model_spec_free(s);
}

/* Compiled: base_link joins B0, flange joins link1 (composite inertia computed here), the
 * geometry in the compiled bodies' frames. */
static void test_compiled(void) {
  fmb_error e;
  fmb_model *m = fmb_model_load(URDF("arm_model.yaml"), &e);
  CHECK(m != NULL);
  if (!m)
    return;
  CHECK(fmb_model_nbody(m) == 3 && fmb_model_ny(m) == 3);
  CHECK_NEAR(fmb_model_total_mass(m), 2.0 + 0.5 + 1.5 + 0.8, 1e-15);
  int b1 = fmb_model_find_body(m, "link1");
  CHECK(b1 >= 0 && fmb_model_find_body(m, "flange") < 0 && fmb_model_find_body(m, "base_link") < 0);
  if (b1 < 0) {
    fmb_model_free(m);
    return;
  }
  CHECK_NEAR(fmb_model_body_mass(m, b1), 2.5, 1e-15);
  /* inertia of link1 + flange about link1's origin, term by term */
  double Rf[9], tf[3] = {0, 0, 0.5}, cf[3], Rx3[9], If[9];
  double I0[9] = {0.002, 0.0001, 0, 0.0001, 0.003, 0.0002, 0, 0.0002, 0.004};
  ry(0.4, Rf);
  rx(0.3, Rx3);
  rotate_inertia(Rx3, I0, If); /* in the flange frame */
  rotate_inertia(Rf, If, If);  /* in link1's */
  double x[3] = {0.1, 0, 0};
  mulv(Rf, x, cf);
  for (int k = 0; k < 3; k++)
    cf[k] += tf[k];
  double c1[3] = {0, 0, 0.25}, Io[9];
  const double I1[9] = {0.05, 0, 0, 0, 0.05, 0, 0, 0, 0.01};
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 3; k++)
      Io[3 * r + k] =
          I1[3 * r + k] + If[3 * r + k] +
          2.0 * ((r == k) * (c1[0] * c1[0] + c1[1] * c1[1] + c1[2] * c1[2]) - c1[r] * c1[k]) +
          0.5 * ((r == k) * (cf[0] * cf[0] + cf[1] * cf[1] + cf[2] * cf[2]) - cf[r] * cf[k]);
  check_mat(m->body[b1].J0, Io, 1e-14);
  for (int k = 0; k < 3; k++)
    CHECK_NEAR(m->body[b1].S0[k], 2.0 * c1[k] + 0.5 * cf[k], 1e-15);
  /* shoulder on B0: base_link's frame composed in; elbow on link1: flange's composed in */
  int hs = fmb_model_find_hinge(m, "shoulder"), he = fmb_model_find_hinge(m, "elbow");
  CHECK(hs >= 0 && he >= 0 && fmb_model_hinge_parent(m, hs) == -1 &&
        fmb_model_hinge_parent(m, he) == b1);
  double R[9], Rb[9], pb[3] = {0, 0, 0.1};
  rz(0.3, Rb), rz(0.8, R);
  check_mat(m->hinge[hs].D0, R, 1e-15);
  CHECK_NEAR(m->hinge[hs].p[0], 0.9, 1e-15);
  CHECK_NEAR(m->hinge[hs].p[2], 0.1, 1e-15);
  double pe[3] = {0.05, 0, 0.02}, q[3];
  mulv(Rf, pe, q);
  for (int k = 0; k < 3; k++)
    CHECK_NEAR(m->hinge[he].p[k], q[k] + tf[k], 1e-15);
  rpy(0.2, -0.1, 0.3, R);
  mul(Rf, R, R);
  check_mat(m->hinge[he].D0, R, 1e-15);
  /* geometry: base_link's box on B0 (inertial frame), the flange's box on link1 */
  CHECK(fmb_model_ngeom(m) == 6 && fmb_model_geom(m, 6) == NULL &&
        fmb_model_geom_body(m, -1) == FMB_BAD_INDEX);
  const fmb_geom *g = fmb_model_geom(m, 0);
  double x0[3] = {0.1, 0, 0}, w[3];
  mulv(Rb, x0, w);
  CHECK(g && fmb_model_geom_body(m, 0) == -1 && !strcmp(g->body, "B0"));
  if (g) {
    CHECK_NEAR(g->pos[0], 0.9 + w[0], 1e-15);
    CHECK_NEAR(g->pos[1], 1.1 + w[1], 1e-15);
    check_mat(g->R, Rb, 1e-15);
  }
  g = fmb_model_geom(m, 3);
  CHECK(g && fmb_model_geom_body(m, 3) == b1 && !strcmp(g->body, "link1"));
  if (g) {
    CHECK_NEAR(g->pos[2], 0.5, 1e-15);
    check_mat(g->R, Rf, 1e-15);
  }
  fmb_model_free(m);
  (void)pb;
}

static char dir[64];

static void write_file(const char *name, const char *text) {
  char p[128];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *fp = fopen(p, "w");
  fputs(text, fp);
  fclose(fp);
}

/* A model on B1 with a prefix: names, coordinates, a YAML body as the parent */
static void test_prefix_and_parent(void) {
  write_file("pp.yaml",
             "format: flexmb-model\nversion: 1\nbodies:\n"
             "  - {name: B1, mass: 10, inertia: [1, 1, 1]}\n"
             "hinges:\n  - {name: H1, type: free, parent: B0, child: B1}\n"
             "urdf:\n"
             "  - {file: " FLEXMB_TEST_DATA "/urdf/arm.urdf, parent: B1, prefix: r_}\n"
             "  - {file: " FLEXMB_TEST_DATA "/urdf/arm.urdf, parent: r_link3, prefix: \"2\"}\n");
  char p[128];
  snprintf(p, sizeof p, "%s/pp.yaml", dir);
  fmb_error e;
  fmb_model *m = fmb_model_load(p, &e);
  CHECK(m != NULL);
  if (!m) {
    fprintf(stderr, "  %s\n", e.msg);
    return;
  }
  CHECK(fmb_model_nbody(m) == 1 + 2 * 3);
  CHECK(fmb_model_find_coord(m, "r_shoulder") >= 0 && fmb_model_find_body(m, "r_link2") >= 0);
  /* "2shoulder" is no identifier: the coordinate is "_2shoulder" */
  CHECK(fmb_model_find_coord(m, "_2shoulder") >= 0 && fmb_model_find_hinge(m, "2shoulder") >= 0);
  int h = fmb_model_find_hinge(m, "2shoulder");
  CHECK(h >= 0 && fmb_model_hinge_parent(m, h) == fmb_model_find_body(m, "r_link3"));
  CHECK_NEAR(fmb_model_total_mass(m), 10 + 2 * 4.8, 1e-12);
  fmb_model_free(m);
}

typedef struct bad_case {
  const char *name;
  const char *urdf; /* NULL: no file (the missing-file case) */
  const char *file; /* the file the message names: "u.urdf" or "m.yaml" */
  int line;
  const char *where; /* "" for none checked */
  const char *fragment;
} bad_case;

#define R0 "<robot name=\"r\">\n"
#define L(n)                                                                                       \
  "<link name=\"" n "\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "      \
  "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n"
#define J(n, t, p, c)                                                                              \
  "<joint name=\"" n "\" type=\"" t "\"><parent link=\"" p "\"/><child link=\"" c "\"/></joint>\n"

static const bad_case bad_cases[] = {
    {"missing file", NULL, "m.yaml", 4, "urdf", "cannot open URDF file"},
    {"malformed XML", R0 L("a") "<link name=\"b\">\n</robot>\n", "u.urdf", 5, "", "malformed XML"},
    {"no robot", "<model name=\"r\"/>\n", "u.urdf", 1, "", "not <robot>"},
    {"unknown joint type", R0 L("a") L("b") J("j", "revolut", "a", "b") "</robot>\n", "u.urdf", 4,
     "joint 'j'", "did you mean 'revolute'"},
    {"planar", R0 L("a") L("b") J("j", "planar", "a", "b") "</robot>\n", "u.urdf", 4, "joint 'j'",
     "planar is not supported"},
    {"mimic",
     R0 L("a") L("b") L("c")
         J("j", "revolute", "a",
           "b") "<joint name=\"k\" type=\"revolute\"><parent link=\"a\"/><child link=\"c\"/>\n"
                "<mimic joint=\"j\"/></joint>\n</robot>\n",
     "u.urdf", 7, "joint 'k'", "<mimic> is not supported"},
    {"xacro property",
     "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n"
     "<xacro:property name=\"l\" value=\"0.5\"/>\n" L("a") "</robot>\n",
     "u.urdf", 2, "", "run xacro first"},
    {"xacro element",
     R0 "<xacro:macro name=\"m\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"/>\n" L(
         "a") "</robot>\n",
     "u.urdf", 2, "", "run xacro first"},
    {"xacro expression", R0 "<link name=\"${prefix}a\"/>\n</robot>\n", "u.urdf", 2, "",
     "run xacro first"},
    {"duplicate link", R0 L("a") L("a") "</robot>\n", "u.urdf", 3, "link 'a'",
     "a second link of this name (first at line 2)"},
    {"duplicate joint",
     R0 L("a") L("b") L("c") J("j", "fixed", "a", "b") J("j", "fixed", "a", "c") "</robot>\n",
     "u.urdf", 6, "joint 'j'", "first at line 5"},
    {"unknown link", R0 L("base") L("b") J("j", "fixed", "bsae", "b") "</robot>\n", "u.urdf", 4,
     "joint 'j'", "parent link 'bsae' does not exist (did you mean 'base'?)"},
    {"two parents",
     R0 L("a") L("b") L("c") J("j", "fixed", "a", "c") J("k", "fixed", "b", "c")
         J("l", "fixed", "a", "b") "</robot>\n",
     "u.urdf", 6, "joint 'k'", "has two parents"},
    {"two roots", R0 L("a") L("b") "</robot>\n", "u.urdf", 3, "link 'b'", "more than one root"},
    {"cycle",
     R0 L("a") L("b") L("c") J("j", "fixed", "a", "b") J("k", "fixed", "c", "c") "</robot>\n",
     "u.urdf", 6, "joint 'k'", "to itself"},
    {"cycle of two",
     R0 L("r") L("b") L("c") J("j", "fixed", "b", "c") J("k", "fixed", "c", "b") "</robot>\n",
     "u.urdf", 6, "joint 'k'", "cycle"},
    {"bad count",
     R0 L("a") L("b") "<joint name=\"j\" type=\"fixed\"><origin xyz=\"1 2\"/><parent "
                      "link=\"a\"/><child link=\"b\"/></joint>\n"
                      "</robot>\n",
     "u.urdf", 4, "joint 'j'", "xyz must be 3 finite numbers"},
    {"non-finite",
     R0 "<link name=\"a\"><inertial><mass value=\"nan\"/><inertia ixx=\"1\" ixy=\"0\" "
        "ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n</robot>\n",
     "u.urdf", 2, "link 'a'", "value must be 1 finite number"},
    {"negative mass",
     R0 "<link name=\"a\"><inertial><mass value=\"-2\"/>\n<inertia ixx=\"1\" ixy=\"0\" "
        "ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n</robot>\n",
     "u.urdf", 2, "link 'a'", "mass must be >= 0, got -2"},
    {"inertia not definite",
     R0 "<link name=\"a\"><inertial><mass value=\"2\"/>\n<inertia ixx=\"1\" "
        "ixy=\"2\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n</robot>\n",
     "u.urdf", 3, "link 'a'", "not positive definite"},
    {"missing inertia entry",
     R0 "<link name=\"a\"><inertial><mass value=\"2\"/>\n<inertia ixx=\"1\" "
        "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n</robot>\n",
     "u.urdf", 3, "link 'a'", "needs the attribute ixy"},
    {"unknown element in link", R0 "<link name=\"a\">\n<inertia/></link>\n</robot>\n", "u.urdf", 3,
     "link 'a'", "unknown element <inertia> in <link>; did you mean <inertial>?"},
    {"unknown element in joint",
     R0 L("a") L("b") "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child "
                      "link=\"b\"/>\n<axes xyz=\"1 0 0\"/></joint>\n"
                      "</robot>\n",
     "u.urdf", 5, "joint 'j'", "unknown element <axes>"},
    {"unknown element in inertial",
     R0 "<link name=\"a\"><inertial><mass value=\"1\"/>\n<com/></inertial></link>\n"
        "</robot>\n",
     "u.urdf", 3, "link 'a'", "unknown element <com> in <inertial>"},
    {"unknown shape",
     R0 "<link name=\"a\"><visual><geometry>\n<capsule radius=\"1\" length=\"2\"/>"
        "</geometry></visual></link>\n</robot>\n",
     "u.urdf", 3, "link 'a'", "unknown element <capsule> in <geometry>"},
    {"unknown robot element", R0 L("a") "<sensor name=\"s\"/>\n</robot>\n", "u.urdf", 3, "robot",
     "unknown element <sensor> in <robot>"},
    {"zero axis",
     R0 L("a") L("b") "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/>"
                      "<child link=\"b\"/>\n<axis xyz=\"0 0 0\"/></joint>\n</robot>\n",
     "u.urdf", 5, "joint 'j'", "must not be zero"},
    {"massless moving link",
     R0 L("a") "<link name=\"b\"/>\n" J("j", "revolute", "a", "b") "</robot>\n", "u.urdf", 3, "b",
     "mass must be > 0, got 0"},
    {"massless welded pair moving",
     R0 L("a") "<link name=\"b\"/>\n<link name=\"c\"/>\n" J("j", "revolute", "a", "b")
         J("k", "fixed", "b", "c") "</robot>\n",
     "u.urdf", 3, "b", "have no mass"},
    {"floating on a moving link",
     R0 L("a") L("b") L("c") J("j", "revolute", "a", "b") J("k", "floating", "b", "c") "</robot>\n",
     "u.urdf", 6, "k", "free hinge must have parent B0"},
    {"duplicate across files", R0 "<link name=\"B1\"/>\n</robot>\n", "u.urdf", 2, "B1",
     "used twice (first at"},
    {"second joint of a name",
     R0 L("a") L("b") L("c") J("j", "revolute", "a", "b") J("j", "revolute", "b", "c") "</robot>\n",
     "u.urdf", 6, "joint 'j'", "a second joint of this name (first at line 5)"},
    {"child link missing", R0 L("a") L("b") J("j", "revolute", "a", "bb") "</robot>\n", "u.urdf", 4,
     "joint 'j'", "child link 'bb' does not exist (did you mean 'b'?)"},
    {"cycle below a chain",
     R0 L("a") L("b") L("c") L("d") J("j", "revolute", "a", "b") J("k", "revolute", "d", "c")
         J("l", "revolute", "c", "d") "</robot>\n",
     "u.urdf", 7, "joint 'k'", "cycle through link 'c'"},
    {"XInclude",
     R0 L("a") "<xi:include xmlns:xi=\"http://www.w3.org/2001/XInclude\" "
               "href=\"b.urdf\"/>\n</robot>\n",
     "u.urdf", 3, "", "element <xi:include>: XInclude is not supported"},
    {"XInclude fallback",
     R0 L("a") "<x:fallback xmlns:x=\"http://www.w3.org/2003/XInclude\"/>\n"
               "</robot>\n",
     "u.urdf", 3, "", "element <x:fallback>: XInclude is not supported"},
    {"XInclude prefix undeclared", R0 L("a") "<xi:include href=\"b.urdf\"/>\n</robot>\n", "u.urdf",
     3, "", "element <xi:include>: XInclude is not supported"},
    {"control character in a name", R0 "<link name=\"a&#9;b\"/>\n</robot>\n", "u.urdf", 2, "",
     "link name 'a\\x09b' is not a valid name"},
};

static void test_bad(void) {
  for (size_t i = 0; i < sizeof bad_cases / sizeof *bad_cases; i++) {
    const bad_case *bc = &bad_cases[i];
    char u[128], mp[128];
    snprintf(u, sizeof u, "%s/u.urdf", dir);
    unlink(u);
    if (bc->urdf)
      write_file("u.urdf", bc->urdf);
    int yaml_body = !strcmp(bc->name, "duplicate across files");
    write_file("m.yaml", yaml_body
                             ? "format: flexmb-model\nversion: 1\nurdf:\n"
                               "  - {file: u.urdf, parent: B1}\nbodies:\n"
                               "  - {name: B1, mass: 1, inertia: [1, 1, 1]}\n"
                               "hinges:\n  - {name: H1, type: revolute, parent: B0, child: B1}\n"
                             : "format: flexmb-model\nversion: 1\nurdf:\n"
                               "  - {file: u.urdf, parent: B0}\n");
    snprintf(mp, sizeof mp, "%s/m.yaml", dir);
    fmb_error e;
    fmb_model *m = fmb_model_load(mp, &e);
    const char *base = strrchr(e.file, '/');
    base = base ? base + 1 : e.file;
    int ok = m == NULL && e.status == (bc->urdf ? FMB_ERR_INPUT : FMB_ERR_IO) &&
             !strcmp(base, bc->file) && e.line == bc->line && strstr(e.msg, bc->fragment) &&
             (!bc->where[0] || !strcmp(e.where, bc->where));
    CHECK(ok);
    if (!ok)
      fprintf(stderr, "  case '%s': got status %d %s:%d: %s: %s\n", bc->name, e.status, e.file,
              e.line, e.where, e.msg);
    fmb_model_free(m);
  }
}

/* What xacro's output and other tools leave in real files is read past with a warning: the
 * xacro namespace declared but unused, a tool's own elements (<drake:...>), <frame>,
 * <self_collision_checking>, and a zero-size placeholder shape (skipped). */
static void test_extensions(void) {
  write_file("u.urdf",
             "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\" "
             "xmlns:drake=\"http://drake.mit.edu\">\n"
             "<link name=\"a\"><self_collision_checking/><visual><geometry><sphere "
             "radius=\"0\"/></geometry></visual></link>\n" L(
                 "b") "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
                      "<dynamics damping=\"0.1\" K=\"7000\" mu_viscous=\"16\"/></joint>\n"
                      "<drake:collision_filter_group name=\"g\"/>\n<frame name=\"f\" link=\"b\"/>\n"
                      "</robot>\n");
  write_file("m.yaml", "format: flexmb-model\nversion: 1\nurdf:\n  - {file: u.urdf, parent: B0}\n");
  char mp[128];
  snprintf(mp, sizeof mp, "%s/m.yaml", dir);
  fmb_error e, *w = NULL;
  int nw = 0;
  fmb_model *m = fmb_model_load_warn(mp, &e, &w, &nw);
  CHECK(m != NULL);
  if (!m)
    fprintf(stderr, "  %s:%d: %s: %s\n", e.file, e.line, e.where, e.msg);
  int zero = 0, ignored = 0;
  for (int i = 0; i < nw; i++) {
    zero += strstr(w[i].msg, "zero size is skipped") && w[i].line == 2;
    ignored += strstr(w[i].msg, "3 elements without dynamics ignored") &&
               strstr(w[i].msg, "<drake:collision_filter_group>") && strstr(w[i].msg, "<frame>") &&
               strstr(w[i].msg, "<self_collision_checking>") &&
               strstr(w[i].msg, "2 attributes URDF does not define ignored: 1 <dynamics K=>, 1 "
                                "<dynamics mu_viscous=>") != NULL;
  }
  CHECK(zero == 1);
  CHECK(ignored == 1);
  CHECK(m && fmb_model_ngeom(m) == 0);
  free(w);
  fmb_model_free(m);
}

/* No entity is expanded or loaded (XXE): a document type declaring an external entity, on a
 * FIFO that would block the reader if it opened it, is refused at the declaration's line
 * without reading it (a 30 s alarm fails the test instead of a hang); an internal one and a
 * parameter entity too. An external DTD named by DOCTYPE is not loaded: the file reads. */
static void test_entities(void) {
  char fifo[128], mp[128];
  snprintf(fifo, sizeof fifo, "%s/secret.xml", dir);
  unlink(fifo);
  CHECK(mkfifo(fifo, 0600) == 0);
  snprintf(mp, sizeof mp, "%s/m.yaml", dir);
  write_file("m.yaml", "format: flexmb-model\nversion: 1\nurdf:\n  - {file: u.urdf, parent: B0}\n");
  static const char *const docs[] = {
      "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n  <!ENTITY ext SYSTEM \"secret.xml\">\n]>\n" R0
          L("a") L("b") J("j", "revolute", "a", "b") "&ext;\n</robot>\n",
      "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n  <!ENTITY ext SYSTEM \"file:///etc/passwd\">\n"
      "]>\n" R0 L("a") L("b") J("j", "revolute", "a", "b") "&ext;\n</robot>\n",
      "<!DOCTYPE robot [\n\n  <!ENTITY n \"b\">\n]>\n" R0 L("a") L("b")
          J("j", "revolute", "a", "&n;") "</robot>\n",
      "<!DOCTYPE robot [<!ENTITY % p SYSTEM \"secret.xml\">\n\n]>\n" R0 L("a") L("b")
          J("j", "revolute", "a", "b") "</robot>\n"};
  static const int lines[] = {3, 3, 3, 1};
  for (int i = 0; i < 4; i++) {
    write_file("u.urdf", docs[i]);
    fmb_error e;
    alarm(30);
    fmb_model *m = fmb_model_load(mp, &e);
    alarm(0);
    CHECK(m == NULL && e.status == FMB_ERR_INPUT && e.line == lines[i] &&
          strstr(e.file, "u.urdf") && strstr(e.msg, "declares entities"));
    if (m || e.line != lines[i])
      fprintf(stderr, "  document %d: %s:%d: %s\n", i, e.file, e.line, e.msg);
    fmb_model_free(m);
  }
  write_file("u.urdf", "<!DOCTYPE robot SYSTEM \"secret.xml\">\n" R0 L("a") L("b")
                           J("j", "revolute", "a", "b") "</robot>\n");
  fmb_error e;
  alarm(30);
  fmb_model *m = fmb_model_load(mp, &e);
  alarm(0);
  CHECK(m != NULL && fmb_model_nbody(m) == 1);
  fmb_model_free(m);
  unlink(fifo);
}

/* The name table: every name found with its value, a second add of a name keeps the first
 * value, a missing name is -1, a zeroed table grows from nothing (through several rehashes). */
static void test_names(void) {
  enum { N = 20000 };
  static char names[N][16];
  fmbi_names t = {0}, sized;
  CHECK(fmbi_names_find(&t, "a") == -1);
  CHECK(fmbi_names_init(&sized, N) == 0);
  size_t cap0 = sized.cap; /* room for N: never rehashed */
  int ok = 1;
  for (int i = 0; i < N; i++) {
    snprintf(names[i], sizeof names[i], "link%d", i);
    ok &= fmbi_names_add(&t, names[i], i) == -1 && fmbi_names_add(&sized, names[i], i) == -1;
  }
  CHECK(ok && t.n == N && sized.n == N && 2 * t.n <= t.cap && sized.cap == cap0);
  for (int i = 0; i < N; i++)
    ok &= fmbi_names_find(&t, names[i]) == i && fmbi_names_find(&sized, names[i]) == i;
  CHECK(ok);
  char again[16] = "link17"; /* another pointer, the same text */
  CHECK(fmbi_names_add(&t, again, 99) == 17 && fmbi_names_find(&t, "link17") == 17);
  CHECK(fmbi_names_find(&t, "link20000") == -1 && fmbi_names_find(&t, "") == -1 &&
        fmbi_names_find(&t, "link") == -1);
  fmbi_names_free(&t);
  fmbi_names_free(&sized);
  CHECK(t.slot == NULL && fmbi_names_find(&t, "link1") == -1);
}

/* m.yaml in dir mounting the given file on B0 */
static void write_mount(const char *file) {
  char text[256];
  snprintf(text, sizeof text,
           "format: flexmb-model\nversion: 1\nurdf:\n  - file: %s\n    parent: B0\n", file);
  write_file("m.yaml", text);
}

/* A chain of n links (l0 .. l{n-1}, joints j1 ..), the last link named dup when dup is set. */
static void write_chain(const char *name, int n, const char *dup) {
  char p[128];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *fp = fopen(p, "w");
  fprintf(fp, "<robot name=\"chain\">\n");
  for (int i = 0; i < n; i++)
    fprintf(fp, "<link name=\"%s%d\"/>\n", dup && i == n - 1 ? dup : "l",
            dup && i == n - 1 ? 0 : i);
  for (int i = 1; i < n; i++)
    fprintf(fp,
            "<joint name=\"j%d\" type=\"revolute\"><parent link=\"l%d\"/><child link=\"l%d\"/>"
            "</joint>\n",
            i, i - 1, i);
  fprintf(fp, "</robot>\n");
  fclose(fp);
}

/* Large files: a 4000-link chain is read whole (every joint's ends found by name); a second
 * link of a name at the end names the first's line; a file beyond the body bound is refused at
 * the first link beyond it, before its tree is built. */
static void test_large(void) {
  char mp[128];
  snprintf(mp, sizeof mp, "%s/m.yaml", dir);
  write_mount("c.urdf");
  write_chain("c.urdf", 4000, NULL);
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(mp, &e);
  CHECK(s && s->n_bodies == 4000 && s->n_hinges == 4000);
  if (s) {
    const fmb_hinge_spec *h = hinge(s, "j3999");
    CHECK(h && !strcmp(h->parent, "l3998") && !strcmp(h->child, "l3999"));
  }
  fmb_model_spec_free(s);
  write_chain("c.urdf", 4000, "l"); /* the last link is a second "l0" */
  s = fmb_model_spec_load(mp, &e);
  CHECK(!s && e.line == 4001 && strstr(e.msg, "a second link of this name (first at line 2)"));
  fmb_model_spec_free(s);
  char p[128]; /* 5001 joints: refused at the first beyond, before the tree is built */
  snprintf(p, sizeof p, "%s/c.urdf", dir);
  FILE *fp = fopen(p, "w");
  fprintf(fp, "<robot name=\"r\">\n<link name=\"a\"/>\n");
  for (int i = 0; i < 5001; i++)
    fprintf(fp,
            "<joint name=\"j%d\" type=\"fixed\"><parent link=\"a\"/><child link=\"a\"/></joint>\n",
            i);
  fprintf(fp, "</robot>\n");
  fclose(fp);
  s = fmb_model_spec_load(mp, &e);
  CHECK(!s && e.line == 5003 && strstr(e.msg, "the robot has 5001 joints and 1 link:"));
  fmb_model_spec_free(s);
  fp = fopen(p, "w"); /* 50001 shapes: refused at the first beyond, naming its link */
  fprintf(fp, "<robot name=\"r\">\n<link name=\"a\">\n");
  for (int i = 0; i < 50001; i++)
    fprintf(fp, "<visual><geometry><sphere radius=\"1\"/></geometry></visual>\n");
  fprintf(fp, "</link>\n</robot>\n");
  fclose(fp);
  s = fmb_model_spec_load(mp, &e);
  CHECK(!s && e.line == 50003 && !strcmp(e.where, "link 'a'") &&
        strstr(e.msg, "more than 50000 shapes (<visual> and <collision>) in the model"));
  fmb_model_spec_free(s);
  write_chain("c.urdf", 5001, NULL);
  s = fmb_model_spec_load(mp, &e);
  CHECK(!s && e.status == FMB_ERR_INPUT && e.line == 5002 &&
        strstr(e.msg, "the robot has 5001 links: flexmb takes at most 5000 bodies"));
  if (s || !strstr(e.msg, "5001 links"))
    fprintf(stderr, "  got %s:%d: %s\n", e.file, e.line, e.msg);
  fmb_model_spec_free(s);
}

/* Visuals naming robot-level materials (defined after the links, one per link, and a second
 * "m7" that the first of the name overrides) take their colours from the table of them. */
static void test_materials_by_name(void) {
  enum { N = 3000 };
  char p[128], mp[128];
  snprintf(p, sizeof p, "%s/mat.urdf", dir);
  snprintf(mp, sizeof mp, "%s/m.yaml", dir);
  FILE *fp = fopen(p, "w");
  fprintf(fp, "<robot name=\"r\">\n");
  for (int i = 0; i < N; i++)
    fprintf(fp,
            "<link name=\"l%d\"><visual><geometry><sphere radius=\"0.1\"/></geometry>"
            "<material name=\"m%d\"/></visual></link>\n",
            i, i);
  for (int i = 1; i < N; i++)
    fprintf(fp,
            "<joint name=\"j%d\" type=\"fixed\"><parent link=\"l%d\"/><child link=\"l%d\"/>"
            "</joint>\n",
            i, i - 1, i);
  for (int i = 0; i < N; i++)
    fprintf(fp, "<material name=\"m%d\"><color rgba=\"%.17g 0 0 1\"/></material>\n", i,
            (double)i / N);
  fprintf(fp, "<material name=\"m7\"><color rgba=\"0 1 0 1\"/></material>\n</robot>\n");
  fclose(fp);
  write_mount("mat.urdf");
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(mp, &e);
  CHECK(s && s->n_geoms == N);
  int ok = s != NULL;
  for (int i = 0; s && i < s->n_geoms && i < N; i++)
    ok &= s->geoms[i].rgba[0] == (double)i / N && s->geoms[i].rgba[1] == 0;
  CHECK(ok);
  fmb_model_spec_free(s);
}

/* Up to 20 warnings of a file are said, the rest counted in one more. */
static void test_warning_cap(void) {
  char p[128], mp[128];
  snprintf(p, sizeof p, "%s/w.urdf", dir);
  snprintf(mp, sizeof mp, "%s/m.yaml", dir);
  FILE *fp = fopen(p, "w");
  fprintf(fp, "<robot name=\"r\">\n");
  for (int i = 0; i <= 30; i++)
    fprintf(fp, "<link name=\"l%d\"/>\n", i);
  for (int i = 1; i <= 30; i++)
    fprintf(fp,
            "<joint name=\"j%d\" type=\"revolute\"><parent link=\"l%d\"/><child link=\"l%d\"/>"
            "<dynamics friction=\"0.5\"/></joint>\n",
            i, i - 1, i);
  fprintf(fp, "</robot>\n");
  fclose(fp);
  write_mount("w.urdf");
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(mp, &e);
  CHECK(s && s->n_warnings == 21);
  if (s && s->n_warnings == 21) {
    CHECK(strstr(s->warnings[19].msg, "friction 0.5 ignored") && s->warnings[19].line == 52);
    CHECK(strstr(s->warnings[20].msg, "10 more warnings of this file not shown") &&
          s->warnings[20].line == 53);
  }
  fmb_model_spec_free(s);
}

/* Files that are not regular: a directory is an I/O error with errno's text (EISDIR) at the
 * urdf: entry; a FIFO (no writer: an open without O_NONBLOCK would wait) and a device are
 * refused before a byte is read; and libxml2 never prints (stderr stays empty). */
static void test_files(void) {
  char p[128], mp[128], errf[128];
  snprintf(mp, sizeof mp, "%s/m.yaml", dir);
  snprintf(errf, sizeof errf, "%s/stderr.txt", dir);
  fflush(stderr);
  int saved = dup(2), fd = open(errf, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  dup2(fd, 2);
  close(fd);
  snprintf(p, sizeof p, "%s/d.urdf", dir);
  mkdir(p, 0700);
  write_mount("d.urdf");
  fmb_error e1, e2, e3, e4;
  fmb_model_spec *s1 = fmb_model_spec_load(mp, &e1);
  snprintf(p, sizeof p, "%s/f.urdf", dir);
  mkfifo(p, 0600);
  write_mount("f.urdf");
  alarm(20);
  fmb_model_spec *s2 = fmb_model_spec_load(mp, &e2);
  alarm(0);
  write_file("u.urdf", "<robot name=\"r\">\n<link name=\"a\">\n<xi:include/>\n</robot>\n");
  write_mount("u.urdf");
  fmb_model_spec *s3 = fmb_model_spec_load(mp, &e3);
  write_file("u.urdf", "<robot name=\"r\">\n<link name=\"a\">\n</robot>\n");
  fmb_model_spec *s4 = fmb_model_spec_load(mp, &e4);
  fflush(stderr);
  dup2(saved, 2);
  close(saved);
  struct stat sb;
  CHECK(stat(errf, &sb) == 0 && sb.st_size == 0);
  CHECK(!s1 && e1.status == FMB_ERR_IO && e1.errnum == EISDIR && e1.line == 4 &&
        !strcmp(e1.where, "urdf") && strstr(e1.msg, "d.urdf': Is a directory"));
  CHECK(!s2 && e2.status == FMB_ERR_INPUT && e2.line == 4 &&
        strstr(e2.msg, "is a FIFO (named pipe), not a regular file"));
  CHECK(!s3 && e3.status == FMB_ERR_INPUT && strstr(e3.msg, "malformed XML"));
  CHECK(!s4 && e4.status == FMB_ERR_INPUT && e4.line == 4 && strstr(e4.msg, "malformed XML"));
  fmb_model_spec_free(s1);
  fmb_model_spec_free(s2);
  fmb_model_spec_free(s3);
  fmb_model_spec_free(s4);
  snprintf(p, sizeof p, "%s/dev.urdf", dir);
  if (mknod(p, S_IFCHR | 0600, makedev(1, 3)) == 0) { /* root only: the null device */
    write_mount("dev.urdf");
    fmb_model_spec *s5 = fmb_model_spec_load(mp, &e1);
    CHECK(!s5 && e1.status == FMB_ERR_INPUT && strstr(e1.msg, "is a character device"));
    fmb_model_spec_free(s5);
  }
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/fmb_urdf_XXXXXX");
  if (!mkdtemp(dir))
    return 1;
  RUN_CASE(test_links());
  RUN_CASE(test_joints());
  RUN_CASE(test_geometry());
  RUN_CASE(test_compiled());
  RUN_CASE(test_prefix_and_parent());
  RUN_CASE(test_bad());
  RUN_CASE(test_extensions());
  RUN_CASE(test_entities());
  RUN_CASE(test_names());
  RUN_CASE(test_large());
  RUN_CASE(test_materials_by_name());
  RUN_CASE(test_warning_cap());
  RUN_CASE(test_files());
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0)
    fprintf(stderr, "could not remove %s\n", dir);
  TEST_MAIN_END();
}
