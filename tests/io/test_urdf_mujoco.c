/* Real-world URDF arms (tests/data/urdf/real, SOURCES.md) loaded by flexmb's model-file
 * interface (`urdf:` entries) against the same files loaded by MuJoCo's own URDF parser:
 * generalized accelerations on random states and link poses, with the arm on the inertial
 * frame (fixed base) and on a free-floating spacecraft body B1 (free base), and the output of
 * `flexmb eval` for one arm.
 *
 * MuJoCo side. mj_loadXML reads URDF with its compiler defaults for URDF. It would need the
 * mesh files of the <visual> and <collision> shapes, which are not kept here, so it reads a
 * copy of the file with those two elements removed (libxml2; every <link>, <joint>,
 * <inertial>, <origin>, <axis>, <limit> and <dynamics> is left as it is: the kinematics and the
 * inertia are untouched). With no geoms left, inertiafromgeom (auto: only for links without
 * <inertial>) and discardvisual have nothing to act on, and there are no contacts. A copy with
 * <mujoco><compiler fusestatic="false"/></mujoco> keeps the links fixed to their parents as
 * bodies of their own (MuJoCo fuses them by default), so that every link frame can be compared;
 * the test checks that fusing changes no acceleration, nor does inertiafromgeom="false".
 * Gravity is set to 0, joint limits and contacts are disabled (every state is inside the
 * limits: the limit constraints are inactive there anyway), and the frictionloss and armature
 * a URDF <dynamics friction> could map to are set to 0 (flexmb has neither). The URDF damping
 * is MuJoCo's dof_damping, a passive force -c q̇, as flexmb's hinge damping.
 *
 * Free base. MuJoCo's URDF reader cannot put a free joint under the root link, so the URDF is
 * loaded (fusestatic off), saved as MJCF (mj_saveLastXML), the worldbody's content wrapped in
 * <body name="B1"><freejoint/><inertial .../><body name="urdf_mount" pos quat> ... and the
 * result reloaded. mj_saveLastXML writes numbers with 6 significant digits, so after the reload
 * the links' numbers (body_pos, body_quat, body_ipos, body_iquat, body_mass, body_inertia,
 * jnt_pos, jnt_axis, dof_damping) are copied from the fixed-base model, by name: the free
 * model is then the fixed one, to the last bit, under a free body.
 *
 * Coordinates are matched by joint name (flexmb names a URDF joint's coordinate after the
 * joint). MuJoCo's free joint has qpos [r; quat] and qvel [v; omega_body] (omega in the body
 * frame); flexmb's quaternion free hinge has rates [ṙ; omega] with omega in inertial
 * components (conventions §3), so omega = R omega_body and, since d/dt (R^T omega) =
 * R^T omega_dot - R^T (omega x omega) = R^T omega_dot, MuJoCo's angular qacc is
 * R^T omega_dot of flexmb's.
 *
 * Agreement: max_i |a_flexmb_i - a_mujoco_i| / max(1, max_i |a_mujoco_i|) <= 1e-10 on every
 * state (the relative error of the acceleration vector in the infinity norm, 1 as the floor of
 * the scale), for zero input and for random joint torques, each with the files' damping and
 * with the damping set to 0 in both; link poses (origin and rotation of every link present in
 * both models) to 1e-12. A failing case names the file and the state index. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <math.h>
#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexmb/files.h"
#include "flexmb/flexmb.h"
#include "testshell.h"
#include "testutil.h"

#define ACC_TOL 1e-10
#define POSE_TOL 1e-12
#define N_STATES 25

static const char *const urdf_files[] = {
    "kuka_iiwa14", "franka_panda_arm", "franka_panda_arm_hand", "kinova_jaco_j2s7s300_arm", "ur5",
    "ur10"};
#define N_FILES (int)(sizeof urdf_files / sizeof urdf_files[0])

/* The spacecraft B1 of the free-base cases: 500 kg, an inertia with products of inertia
 * ([Ixx, Iyy, Izz, Ixy, Ixz, Iyz], tensor elements as in URDF and MJCF fullinertia), and where
 * the arm's root link sits on it (URDF origin: x_B1 = Rz(y) Ry(p) Rx(r) x_root + xyz). */
static const double base_mass = 500;
static const double base_inertia[6] = {410, 455, 362, 12.5, -8.25, 5.5};
static const double mount_xyz[3] = {0.6, -0.3, 0.9};
static const double mount_rpy[3] = {0.3, -0.5, 1.1};

static char tmpdir[256];

/* ------------------------------------------------------------------------------------------
 * Random numbers (a fixed sequence: a failing state is found again)
 * ---------------------------------------------------------------------------------------- */

static unsigned long long rng = 88172645463325252ull;
static double urand(double lo, double hi) { /* xorshift64 */
  rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
  return lo + (hi - lo) * (double)(rng >> 11) / 9007199254740992.0;
}

/* ------------------------------------------------------------------------------------------
 * The MuJoCo side
 * ---------------------------------------------------------------------------------------- */

/* Remove every <visual> and <collision> element below node. */
static void strip_shapes(xmlNodePtr node) {
  xmlNodePtr next;
  for (xmlNodePtr c = node->children; c; c = next) {
    next = c->next;
    if (c->type == XML_ELEMENT_NODE &&
        (!xmlStrcmp(c->name, BAD_CAST "visual") || !xmlStrcmp(c->name, BAD_CAST "collision"))) {
      xmlUnlinkNode(c);
      xmlFreeNode(c);
    } else
      strip_shapes(c);
  }
}

/* The URDF src copied to dst without its shapes; compiler: NULL or the attributes of a
 * <mujoco><compiler/></mujoco> added to the robot (name="value" pairs, name first). */
static int write_stripped(const char *src, const char *dst, const char *const *compiler) {
  xmlDocPtr doc = xmlReadFile(src, NULL, XML_PARSE_NONET);
  if (!doc)
    return -1;
  xmlNodePtr robot = xmlDocGetRootElement(doc);
  strip_shapes(robot);
  if (compiler) {
    xmlNodePtr mj = xmlNewChild(robot, NULL, BAD_CAST "mujoco", NULL);
    xmlNodePtr cp = xmlNewChild(mj, NULL, BAD_CAST "compiler", NULL);
    for (int k = 0; compiler[k]; k += 2)
      xmlNewProp(cp, BAD_CAST compiler[k], BAD_CAST compiler[k + 1]);
  }
  int rc = xmlSaveFile(dst, doc) < 0 ? -1 : 0;
  xmlFreeDoc(doc);
  return rc;
}

/* Gravity 0, no limits, no contacts, no frictionloss or armature (see the top comment). */
static void mj_settle(mjModel *m) {
  mju_zero(m->opt.gravity, 3);
  m->opt.disableflags |= mjDSBL_LIMIT | mjDSBL_CONTACT;
  for (int v = 0; v < m->nv; v++)
    m->dof_frictionloss[v] = 0, m->dof_armature[v] = 0;
}

static mjModel *mj_load(const char *path) {
  char msg[1000] = "";
  mjModel *m = mj_loadXML(path, NULL, msg, sizeof msg);
  if (!m)
    fprintf(stderr, "MuJoCo cannot load %s: %s\n", path, msg);
  else
    mj_settle(m);
  return m;
}

/* URDF's rpy as a quaternion [w x y z]: R = Rz(y) Ry(p) Rx(r), q = qz qy qx. */
static void rpy_quat(const double rpy[3], double q[4]) {
  double qx[4] = {cos(rpy[0] / 2), sin(rpy[0] / 2), 0, 0};
  double qy[4] = {cos(rpy[1] / 2), 0, sin(rpy[1] / 2), 0};
  double qz[4] = {cos(rpy[2] / 2), 0, 0, sin(rpy[2] / 2)};
  double t[4];
  mju_mulQuat(t, qz, qy);
  mju_mulQuat(q, t, qx);
}

static void set_attr(xmlNodePtr n, const char *name, int k, const double *v) {
  char s[256] = "";
  for (int i = 0; i < k; i++)
    snprintf(s + strlen(s), sizeof s - strlen(s), i ? " %.17g" : "%.17g", v[i]);
  xmlNewProp(n, BAD_CAST name, BAD_CAST s);
}

/* The saved MJCF mjcf rewritten to dst with the worldbody's content under the free body B1
 * and a mount body at the URDF origin. */
static int wrap_free(const char *mjcf, const char *dst) {
  xmlDocPtr doc = xmlReadFile(mjcf, NULL, XML_PARSE_NONET);
  if (!doc)
    return -1;
  xmlNodePtr wb = NULL;
  for (xmlNodePtr c = xmlDocGetRootElement(doc)->children; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE && !xmlStrcmp(c->name, BAD_CAST "worldbody"))
      wb = c;
  if (!wb)
    return xmlFreeDoc(doc), -1;
  xmlNodePtr kids = wb->children;
  wb->children = wb->last = NULL;
  xmlNodePtr b1 = xmlNewChild(wb, NULL, BAD_CAST "body", NULL);
  xmlNewProp(b1, BAD_CAST "name", BAD_CAST "B1");
  xmlNewChild(b1, NULL, BAD_CAST "freejoint", NULL);
  xmlNodePtr in = xmlNewChild(b1, NULL, BAD_CAST "inertial", NULL);
  double zero[3] = {0, 0, 0}, q[4];
  set_attr(in, "pos", 3, zero);
  set_attr(in, "mass", 1, &base_mass);
  set_attr(in, "fullinertia", 6, base_inertia);
  xmlNodePtr mount = xmlNewChild(b1, NULL, BAD_CAST "body", NULL);
  xmlNewProp(mount, BAD_CAST "name", BAD_CAST "urdf_mount");
  rpy_quat(mount_rpy, q);
  set_attr(mount, "pos", 3, mount_xyz);
  set_attr(mount, "quat", 4, q);
  for (xmlNodePtr c = kids, next; c; c = next) {
    next = c->next;
    c->prev = c->next = NULL, c->parent = NULL;
    xmlAddChild(mount, c);
  }
  int rc = xmlSaveFile(dst, doc) < 0 ? -1 : 0;
  xmlFreeDoc(doc);
  return rc;
}

/* MuJoCo keeps a body's inertia as principal moments body_inertia in principal axes
 * body_iquat, found by mju_eig3, which stops short of double precision: the tensors it gives
 * back differ from the file's by up to 1e-7 relative (measured on the Panda's links), and the
 * accelerations by as much. So the principal axes are refined here from the exact tensor I
 * (body frame): A = R^T I R, nearly diagonal, is diagonalized by Jacobi rotations to the last
 * bit, A = V D V^T, and the body gets the axes R V and the moments D. */
static void jacobi_rotate(double A[9], double V[9], int p, int q) {
  if (A[3 * p + q] == 0)
    return;
  double th = (A[3 * q + q] - A[3 * p + p]) / (2 * A[3 * p + q]);
  double t = (th >= 0 ? 1 : -1) / (fabs(th) + sqrt(th * th + 1)), c = 1 / sqrt(t * t + 1);
  double J[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T[9];
  J[3 * p + p] = c, J[3 * q + q] = c, J[3 * p + q] = t * c, J[3 * q + p] = -t * c;
  mju_mulMatTMat(T, J, A, 3, 3, 3); /* A = J^T A J */
  mju_mulMatMat(A, T, J, 3, 3, 3);
  mju_mulMatMat(T, V, J, 3, 3, 3); /* V = V J */
  mju_copy(V, T, 9);
}

static void mj_refine_inertia(mjModel *m, int b, const double I[9]) {
  double R[9], T[9], A[9], V[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  mju_quat2Mat(R, m->body_iquat + 4 * b);
  mju_mulMatTMat(T, R, I, 3, 3, 3);
  mju_mulMatMat(A, T, R, 3, 3, 3);
  for (int sweep = 0; sweep < 8; sweep++)
    jacobi_rotate(A, V, 0, 1), jacobi_rotate(A, V, 0, 2), jacobi_rotate(A, V, 1, 2);
  mju_mulMatMat(T, R, V, 3, 3, 3);
  mju_mat2Quat(m->body_iquat + 4 * b, T);
  for (int k = 0; k < 3; k++)
    m->body_inertia[3 * b + k] = A[4 * k];
}

/* The tensor of URDF <inertia> elements [ixx iyy izz ixy ixz iyz] turned by R: R I R^T. */
static void tensor(const double e[6], const double R[9], double I[9]) {
  double C[9] = {e[0], e[3], e[4], e[3], e[1], e[5], e[4], e[5], e[2]}, T[9];
  mju_mulMatMat(T, R, C, 3, 3, 3);
  mju_mulMatMatT(I, T, R, 3, 3, 3);
}

static void attr_numbers(xmlNodePtr n, const char *attr, int k, double *v) {
  xmlChar *s = n ? xmlGetProp(n, BAD_CAST attr) : NULL;
  char *p = (char *)s;
  for (int i = 0; i < k; i++)
    v[i] = p ? strtod(p, &p) : 0;
  xmlFree(s);
}

static xmlNodePtr child(xmlNodePtr n, const char *name) {
  for (xmlNodePtr c = n ? n->children : NULL; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE && !xmlStrcmp(c->name, BAD_CAST name))
      return c;
  return NULL;
}

/* Every link of the URDF file with an <inertial>: its body in m (unfused: one body per link)
 * gets the exact tensor of the file, R(rpy) I R(rpy)^T, in refined principal axes. */
static void mj_refine_links(mjModel *m, const char *urdf) {
  xmlDocPtr doc = xmlReadFile(urdf, NULL, XML_PARSE_NONET);
  for (xmlNodePtr l = doc ? xmlDocGetRootElement(doc)->children : NULL; l; l = l->next) {
    xmlNodePtr in = child(l, "inertial");
    xmlChar *name = in ? xmlGetProp(l, BAD_CAST "name") : NULL;
    int b = name ? mj_name2id(m, mjOBJ_BODY, (const char *)name) : -1;
    xmlFree(name);
    if (b <= 0 || l->type != XML_ELEMENT_NODE || xmlStrcmp(l->name, BAD_CAST "link"))
      continue;
    double rpy[3], q[4], R[9], e[6], I[9];
    static const char *const keys[6] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
    attr_numbers(child(in, "origin"), "rpy", 3, rpy);
    for (int k = 0; k < 6; k++)
      attr_numbers(child(in, "inertia"), keys[k], 1, e + k);
    rpy_quat(rpy, q);
    mju_quat2Mat(R, q);
    tensor(e, R, I);
    mj_refine_inertia(m, b, I);
  }
  xmlFreeDoc(doc);
}

/* The numbers of every body and joint of src copied into dst by name (see the top). */
static void mj_copy_numbers(const mjModel *src, mjModel *dst) {
  for (int b = 1; b < src->nbody; b++) {
    int k = mj_name2id(dst, mjOBJ_BODY, mj_id2name(src, mjOBJ_BODY, b));
    if (k < 0)
      continue;
    mju_copy(dst->body_pos + 3 * k, src->body_pos + 3 * b, 3);
    mju_copy(dst->body_quat + 4 * k, src->body_quat + 4 * b, 4);
    mju_copy(dst->body_ipos + 3 * k, src->body_ipos + 3 * b, 3);
    mju_copy(dst->body_iquat + 4 * k, src->body_iquat + 4 * b, 4);
    mju_copy(dst->body_inertia + 3 * k, src->body_inertia + 3 * b, 3);
    dst->body_mass[k] = src->body_mass[b];
  }
  for (int j = 0; j < src->njnt; j++) {
    int k = mj_name2id(dst, mjOBJ_JOINT, mj_id2name(src, mjOBJ_JOINT, j));
    if (k < 0)
      continue;
    mju_copy(dst->jnt_pos + 3 * k, src->jnt_pos + 3 * j, 3);
    mju_copy(dst->jnt_axis + 3 * k, src->jnt_axis + 3 * j, 3);
    mju_copy(dst->jnt_range + 2 * k, src->jnt_range + 2 * j, 2);
    dst->dof_damping[dst->jnt_dofadr[k]] = src->dof_damping[src->jnt_dofadr[j]];
  }
}

/* The free-base MuJoCo model of the (fusestatic off) fixed-base model fixed. */
static mjModel *mj_free_model(const mjModel *fixed, const char *name) {
  char saved[512], wrapped[512], msg[1000] = "";
  snprintf(saved, sizeof saved, "%s/%s_saved.xml", tmpdir, name);
  snprintf(wrapped, sizeof wrapped, "%s/%s_free.xml", tmpdir, name);
  if (!mj_saveLastXML(saved, fixed, msg, sizeof msg)) {
    fprintf(stderr, "mj_saveLastXML: %s\n", msg);
    return NULL;
  }
  if (wrap_free(saved, wrapped) != 0)
    return NULL;
  mjModel *m = mj_load(wrapped);
  if (m) {
    double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, I[9];
    mj_copy_numbers(fixed, m);
    tensor(base_inertia, E, I);
    mj_refine_inertia(m, mj_name2id(m, mjOBJ_BODY, "B1"), I);
  }
  return m;
}

/* ------------------------------------------------------------------------------------------
 * The flexmb side
 * ---------------------------------------------------------------------------------------- */

/* The model file of an arm on B0 (free == 0) or on the free body B1, pointing at the URDF by
 * its absolute path. */
static int write_model(const char *yaml, const char *urdf, int free) {
  FILE *fp = fopen(yaml, "w");
  if (!fp)
    return -1;
  fprintf(fp, "format: flexmb-model\nversion: 1\nname: urdf_check\n");
  if (free) {
    const double *I = base_inertia;
    fprintf(fp,
            "bodies:\n  - name: B1\n    mass: %.17g\n    inertia: [%.17g, %.17g, %.17g, %.17g, "
            "%.17g, %.17g]\nhinges:\n  - {name: H1, type: free, parent: B0, child: B1, "
            "attitude: quaternion}\n",
            base_mass, I[0], I[1], I[2], I[3], I[4], I[5]);
    fprintf(fp,
            "urdf:\n  - file: %s\n    parent: B1\n    origin: {xyz: [%.17g, %.17g, %.17g], rpy: "
            "[%.17g, %.17g, %.17g]}\n",
            urdf, mount_xyz[0], mount_xyz[1], mount_xyz[2], mount_rpy[0], mount_rpy[1],
            mount_rpy[2]);
  } else
    fprintf(fp, "urdf:\n  - {file: %s, parent: B0}\n", urdf);
  return fclose(fp) ? -1 : 0;
}

/* The model of the file yaml; with zero_damping, every hinge's damping set to 0 first. */
static fmb_model *fmb_load(const char *yaml, int zero_damping) {
  fmb_error err = {0};
  fmb_model_spec *sp = fmb_model_spec_load(yaml, &err);
  fmb_model *m = NULL;
  if (sp) {
    for (int h = 0; zero_damping && h < sp->n_hinges; h++)
      sp->hinges[h].damping = 0;
    m = fmb_model_compile(sp, &err);
    fmb_model_spec_free(sp);
  }
  if (!m)
    fprintf(stderr, "flexmb cannot load %s: %s:%d: %s: %s\n", yaml, err.file, err.line, err.where,
            err.msg);
  return m;
}

static int const_tau(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)state, (void)wrench;
  const fmb_model *m = ((const void **)user)[0];
  memcpy(tau, ((const void **)user)[1], sizeof(double) * (size_t)fmb_model_ny(m));
  return 0;
}

/* ------------------------------------------------------------------------------------------
 * One arm in both engines, and the map between their coordinates
 * ---------------------------------------------------------------------------------------- */

typedef struct {
  const char *name; /* the file, for messages */
  int free;         /* 1: on the free body B1 */
  mjModel *mj;      /* fusestatic off */
  mjData *md;
  const fmb_model *fm;
  fmb_data *fd;
  int *iy;    /* [mj->njnt] flexmb rate index of joint j's first dof; free joint: H1's */
  int *qi;    /* [mj->njnt] flexmb position index of joint j (hinge and slide joints) */
  int hinge1; /* flexmb's free hinge H1 (free base), -1 */
  double *state, *dstate, *tau, *acc_f; /* flexmb's; acc_f [nv] in MuJoCo's dof order */
  const void *user[2];                  /* const_tau's */
} arm;

static void arm_free(arm *a) {
  if (a->md)
    mj_deleteData(a->md);
  fmb_data_free(a->fd);
  free(a->iy), free(a->qi), free(a->state), free(a->dstate), free(a->tau), free(a->acc_f);
  memset(a, 0, sizeof *a);
}

/* Pair MuJoCo's joints with flexmb's coordinates by name; every coordinate must be paired. */
static int arm_map(arm *a) {
  const mjModel *m = a->mj;
  int paired = 0;
  a->hinge1 = a->free ? fmb_model_find_hinge(a->fm, "H1") : -1;
  for (int j = 0; j < m->njnt; j++) {
    if (m->jnt_type[j] == mjJNT_FREE) {
      a->iy[j] = a->hinge1 >= 0 ? fmb_model_hinge_yoff(a->fm, a->hinge1) : -1;
      a->qi[j] = -1, paired += 6;
    } else {
      const char *jn = mj_id2name(m, mjOBJ_JOINT, j);
      a->iy[j] = fmb_model_find_coord(a->fm, jn);
      a->qi[j] = a->iy[j] >= 0 ? fmb_model_coord_qidx(a->fm, a->iy[j]) : -1;
      if (a->iy[j] < 0)
        fprintf(stderr, "%s: MuJoCo joint %s has no flexmb coordinate\n", a->name, jn);
      else
        paired++;
    }
    if (a->iy[j] < 0)
      return -1;
  }
  if (paired != fmb_model_ny(a->fm) || m->nv != paired) {
    fprintf(stderr, "%s: %d coordinates paired, flexmb has %d, MuJoCo nv %d\n", a->name, paired,
            fmb_model_ny(a->fm), m->nv);
    return -1;
  }
  return 0;
}

static int arm_init(arm *a, const char *name, int free, mjModel *mj, const fmb_model *fm) {
  memset(a, 0, sizeof *a);
  a->name = name, a->free = free, a->mj = mj, a->fm = fm;
  a->md = mj_makeData(mj);
  fmb_error err = {0};
  a->fd = fmb_data_create(fm, NULL, &err);
  int ns = fmb_model_nstate(fm), ny = fmb_model_ny(fm);
  a->iy = calloc((size_t)mj->njnt, sizeof(int));
  a->qi = calloc((size_t)mj->njnt, sizeof(int));
  a->state = calloc((size_t)ns, sizeof(double));
  a->dstate = calloc((size_t)ns, sizeof(double));
  a->tau = calloc((size_t)ny, sizeof(double));
  a->acc_f = calloc((size_t)mj->nv + 1, sizeof(double));
  if (!a->md || !a->fd || !a->iy || !a->qi || !a->state || !a->dstate || !a->tau || !a->acc_f)
    return -1;
  a->user[0] = fm, a->user[1] = a->tau;
  fmb_data_set_input(a->fd, const_tau, a->user);
  return arm_map(a);
}

/* A random state inside the joint limits (a range wider than a turn, or none: one turn about
 * 0 for a hinge, +-0.1 m for a slide), random rates, and random joint torques when torques;
 * the free base anywhere, turning and moving. Set in both engines. */
static void arm_random_state(arm *a, int torques) {
  const mjModel *m = a->mj;
  int nq = fmb_model_nq(a->fm);
  mju_zero(a->md->qfrc_applied, m->nv);
  memset(a->tau, 0, sizeof(double) * (size_t)fmb_model_ny(a->fm));
  for (int j = 0; j < m->njnt; j++) {
    int qa = m->jnt_qposadr[j], va = m->jnt_dofadr[j];
    if (m->jnt_type[j] == mjJNT_FREE) {
      double r[3], q[4], A[9], v[3], wb[3], w[3];
      for (int k = 0; k < 3; k++)
        r[k] = urand(-2, 2), v[k] = urand(-0.5, 0.5), wb[k] = urand(-0.5, 0.5);
      for (int k = 0; k < 4; k++)
        q[k] = urand(-1, 1);
      mju_normalize4(q);
      mju_quat2Mat(A, q);
      mju_mulMatVec(w, A, wb, 3, 3); /* omega inertial = R omega_body */
      mju_copy(a->md->qpos + qa, r, 3), mju_copy(a->md->qpos + qa + 3, q, 4);
      mju_copy(a->md->qvel + va, v, 3), mju_copy(a->md->qvel + va + 3, wb, 3);
      fmb_state_set_free_hinge(a->fm, a->state, a->hinge1, r, A, v, w, NULL);
      continue;
    }
    int slide = m->jnt_type[j] == mjJNT_SLIDE;
    double lo = slide ? -0.1 : -M_PI, hi = -lo;
    if (m->jnt_limited[j] && m->jnt_range[2 * j + 1] - m->jnt_range[2 * j] < 2 * M_PI)
      lo = m->jnt_range[2 * j], hi = m->jnt_range[2 * j + 1];
    double q = lo + (hi - lo) * urand(0.02, 0.98), qd = slide ? urand(-0.2, 0.2) : urand(-2, 2);
    double f = torques ? urand(-5, 5) : 0;
    a->md->qpos[qa] = q, a->md->qvel[va] = qd, a->md->qfrc_applied[va] = f;
    a->state[a->qi[j]] = q, a->state[nq + a->iy[j]] = qd, a->tau[a->iy[j]] = f;
  }
}

/* flexmb's accelerations at the state in a, in MuJoCo's dof order (the free joint's angular
 * part in the body frame). */
static int arm_fmb_acc(arm *a) {
  fmb_error err = {0};
  if (fmb_forward(a->fm, a->fd, 0, a->state, a->dstate, &err) != FMB_OK) {
    fprintf(stderr, "%s: fmb_forward: %s\n", a->name, err.msg);
    return -1;
  }
  const mjModel *m = a->mj;
  const double *ydd = a->dstate + fmb_model_nq(a->fm);
  for (int j = 0; j < m->njnt; j++) {
    int va = m->jnt_dofadr[j];
    if (m->jnt_type[j] != mjJNT_FREE) {
      a->acc_f[va] = ydd[a->iy[j]];
      continue;
    }
    double pos[3], A[9];
    fmb_data_body_pose(a->fd, fmb_model_find_body(a->fm, "B1"), pos, A);
    mju_copy(a->acc_f + va, ydd + a->iy[j], 3);
    mju_mulMatTVec(a->acc_f + va + 3, A, ydd + a->iy[j] + 3, 3, 3); /* R^T omega_dot */
  }
  return 0;
}

/* max_i |a_i - b_i| / max(1, max_i |b_i|) */
static double rel_err(const double *a, const double *b, int n) {
  double d = 0, s = 1;
  for (int i = 0; i < n; i++)
    d = fmax(d, fabs(a[i] - b[i])), s = fmax(s, fabs(b[i]));
  return d / s;
}

/* Largest difference of origin and rotation over the links in both models; *n: how many. */
static double pose_err(const arm *a, int *n) {
  double e = 0;
  *n = 0;
  for (int b = 0; b < fmb_model_nbody(a->fm); b++) {
    int k = mj_name2id(a->mj, mjOBJ_BODY, fmb_model_body_name(a->fm, b));
    if (k <= 0)
      continue;
    double pos[3], A[9];
    fmb_data_body_pose(a->fd, b, pos, A);
    for (int i = 0; i < 3; i++)
      e = fmax(e, fabs(pos[i] - a->md->xpos[3 * k + i]));
    for (int i = 0; i < 9; i++)
      e = fmax(e, fabs(A[i] - a->md->xmat[9 * k + i]));
    (*n)++;
  }
  return e;
}

/* ------------------------------------------------------------------------------------------
 * The comparisons
 * ---------------------------------------------------------------------------------------- */

/* MuJoCo's accelerations of model other at the state, inputs included, of a (joints paired
 * by name), in a's dof order: the same arm compiled with other options. */
static void mj_acc_other(const arm *a, const mjModel *other, mjData *od, double *acc) {
  const mjModel *m = a->mj;
  for (int j = 0; j < m->njnt; j++) {
    int k = mj_name2id(other, mjOBJ_JOINT, mj_id2name(m, mjOBJ_JOINT, j));
    int n = m->jnt_type[j] == mjJNT_FREE ? 6 : 1, nqj = m->jnt_type[j] == mjJNT_FREE ? 7 : 1;
    mju_copy(od->qpos + other->jnt_qposadr[k], a->md->qpos + m->jnt_qposadr[j], nqj);
    mju_copy(od->qvel + other->jnt_dofadr[k], a->md->qvel + m->jnt_dofadr[j], n);
    mju_copy(od->qfrc_applied + other->jnt_dofadr[k], a->md->qfrc_applied + m->jnt_dofadr[j], n);
  }
  mj_forward(other, od);
  for (int j = 0; j < m->njnt; j++) {
    int k = mj_name2id(other, mjOBJ_JOINT, mj_id2name(m, mjOBJ_JOINT, j));
    int n = m->jnt_type[j] == mjJNT_FREE ? 6 : 1;
    mju_copy(acc + m->jnt_dofadr[j], od->qacc + other->jnt_dofadr[k], n);
  }
}

typedef struct {
  double acc, pose;  /* worst errors: flexmb vs MuJoCo accelerations, link poses */
  double options[2]; /* MuJoCo against itself: fusestatic on, inertiafromgeom false */
  int links, states;
} result;

/* N_STATES random states, zero input then random torques, in both engines. */
static void compare_states(arm *a, const char *what, mjModel *const *variants, result *r) {
  double *acc_v = calloc((size_t)a->mj->nv, sizeof(double));
  for (int torques = 0; torques < 2; torques++)
    for (int s = 0; s < N_STATES; s++) {
      arm_random_state(a, torques);
      mj_forward(a->mj, a->md);
      int ok = arm_fmb_acc(a) == 0;
      CHECK(ok);
      if (!ok)
        break;
      double e = rel_err(a->acc_f, a->md->qacc, a->mj->nv);
      int nl;
      double pe = pose_err(a, &nl);
      if (!(e <= ACC_TOL) || !(pe <= POSE_TOL))
        fprintf(stderr, "FAILED: %s (%s, %s input): state %d: acceleration error %.3g, pose %.3g\n",
                a->name, what, torques ? "random torque" : "zero", s, e, pe);
      CHECK(e <= ACC_TOL);
      CHECK(pe <= POSE_TOL);
      r->acc = fmax(r->acc, e), r->pose = fmax(r->pose, pe), r->links = nl, r->states++;
      for (int k = 0; variants && variants[k]; k++) { /* the same arm, other MuJoCo options */
        mjData *od = mj_makeData(variants[k]);
        mj_acc_other(a, variants[k], od, acc_v);
        r->options[k] = fmax(r->options[k], rel_err(acc_v, a->md->qacc, a->mj->nv));
        mj_deleteData(od);
      }
    }
  free(acc_v);
}

static void tmp_path(char *out, size_t n, const char *name, const char *suffix) {
  snprintf(out, n, "%s/%s%s", tmpdir, name, suffix);
}

/* The arm of file name, on B0 (free 0) or on B1 (free 1), with its damping and without. */
static void check_arm(const char *name, int free) {
  char urdf[512], fused[512], nofuse[512], noig[512], yaml[512];
  snprintf(urdf, sizeof urdf, "%s/urdf/real/%s.urdf", FLEXMB_TEST_DATA, name);
  tmp_path(fused, sizeof fused, name, "_fused.urdf");
  tmp_path(nofuse, sizeof nofuse, name, "_nofuse.urdf");
  tmp_path(noig, sizeof noig, name, "_noig.urdf");
  tmp_path(yaml, sizeof yaml, name, free ? "_free.yaml" : "_fixed.yaml");
  const char *nf[] = {"fusestatic", "false", NULL};
  const char *ng[] = {"fusestatic", "false", "inertiafromgeom", "false", NULL};
  CHECK(write_stripped(urdf, fused, NULL) == 0 && write_stripped(urdf, nofuse, nf) == 0 &&
        write_stripped(urdf, noig, ng) == 0 && write_model(yaml, urdf, free) == 0);
  mjModel *mf = mj_load(fused), *mn = mj_load(nofuse), *mg = mj_load(noig);
  if (mn && mg)
    mj_refine_links(mn, urdf), mj_refine_links(mg, urdf);
  mjModel *mj = mn && free ? mj_free_model(mn, name) : mn ? mj_copyModel(NULL, mn) : NULL;
  fmb_model *fm = fmb_load(yaml, 0), *fm0 = fmb_load(yaml, 1);
  CHECK(mf && mn && mg && mj && fm && fm0);
  if (mf && mn && mg && mj && fm && fm0) {
    mjModel *mj0 = mj_copyModel(NULL, mj);
    double c = 0;
    for (int v = 0; v < mj->nv; v++)
      c += mj->dof_damping[v], mj0->dof_damping[v] = 0;
    mjModel *variants[] = {mf, mg, NULL};
    result r = {0};
    for (int zero = 0; zero < 2; zero++) {
      arm a;
      int ok = arm_init(&a, name, free, zero ? mj0 : mj, zero ? fm0 : fm) == 0;
      CHECK(ok);
      if (ok)
        compare_states(&a,
                       zero ? (free ? "free base, no damping" : "fixed base, no damping")
                            : (free ? "free base, damping" : "fixed base, damping"),
                       free || zero ? NULL : variants, &r);
      arm_free(&a);
    }
    printf("%-26s %s base: %3d states, nv %2d, damping sum %g: acceleration error %.2e, link "
           "poses %.2e (%d links)",
           name, free ? "free " : "fixed", r.states, mj->nv, c, r.acc, r.pose, r.links);
    if (!free)
      printf("; MuJoCo fusestatic on %.1e, inertiafromgeom false %.1e", r.options[0], r.options[1]);
    printf("\n");
    /* inertiafromgeom changes nothing (no geoms). Fusing adds the fixed links' inertia to
     * their parent's, whose principal axes mju_eig3 finds only to ~1e-8 (not refined here:
     * the fused tensor is MuJoCo's own sum), so fusing may move the accelerations by that. */
    CHECK(r.options[1] <= 1e-13);
    CHECK(r.options[0] <= 1e-6);
    mj_deleteModel(mj0);
  }
  mjModel *all[] = {mf, mn, mg, mj};
  for (int k = 0; k < 4; k++)
    if (all[k])
      mj_deleteModel(all[k]);
  fmb_model_free(fm), fmb_model_free(fm0);
}

/* ------------------------------------------------------------------------------------------
 * The command line: flexmb eval MODEL.yaml STATES.csv against MuJoCo
 * ---------------------------------------------------------------------------------------- */

/* A states file of the arm's joints (q, dq, tau_q columns by joint name) on random states, and
 * MuJoCo's accelerations of those states in mj_acc [rows][nv]. */
static int write_states(arm *a, const char *csv, int rows, double *mj_acc) {
  const mjModel *m = a->mj;
  FILE *fp = fopen(csv, "w");
  if (!fp)
    return -1;
  const char *fmt[3] = {"%s", "d%s", "tau_%s"};
  for (int c = 0; c < 3 * m->njnt; c++) {
    if (c)
      fputc(',', fp);
    fprintf(fp, fmt[c / m->njnt], mj_id2name(m, mjOBJ_JOINT, c % m->njnt));
  }
  fprintf(fp, "\n");
  for (int r = 0; r < rows; r++) {
    arm_random_state(a, 1);
    mj_forward(a->mj, a->md);
    mju_copy(mj_acc + r * m->nv, a->md->qacc, m->nv);
    for (int c = 0; c < 3 * m->njnt; c++) {
      int j = c % m->njnt;
      const double *src = c < m->njnt       ? a->md->qpos + m->jnt_qposadr[j]
                          : c < 2 * m->njnt ? a->md->qvel + m->jnt_dofadr[j]
                                            : a->md->qfrc_applied + m->jnt_dofadr[j];
      fprintf(fp, c ? ",%.17g" : "%.17g", *src);
    }
    fprintf(fp, "\n");
  }
  return fclose(fp) ? -1 : 0;
}

/* The CLI's output (a header dd<coord>..., then a row per state) against MuJoCo's. */
static double read_eval(const arm *a, const char *out, int rows, const double *mj_acc) {
  const mjModel *m = a->mj;
  FILE *fp = fopen(out, "r");
  char line[20000];
  int dof[64], nc = 0, r = 0;
  double worst = -1, acc[64];
  if (!fp || !fgets(line, sizeof line, fp) || m->nv > 64)
    return fp ? fclose(fp), -1 : -1;
  for (char *tok = strtok(line, ",\n"); tok && nc < 64; tok = strtok(NULL, ",\n")) {
    int j = strncmp(tok, "dd", 2) ? -1 : mj_name2id(m, mjOBJ_JOINT, tok + 2);
    dof[nc++] = j >= 0 ? m->jnt_dofadr[j] : -1;
  }
  for (; r < rows && fgets(line, sizeof line, fp); r++) {
    char *p = line;
    for (int c = 0; c < nc; c++, p += strcspn(p, ","), p += *p == ',')
      if (dof[c] >= 0)
        acc[dof[c]] = strtod(p, NULL);
    worst = fmax(worst, rel_err(acc, mj_acc + r * m->nv, m->nv));
  }
  fclose(fp);
  return r == rows && nc == m->nv ? worst : -1;
}

static void check_cli_eval(const char *name) {
  char urdf[512], nofuse[512], yaml[512], csv[512], out[512], cmd[2048];
  enum { ROWS = 20 };
  snprintf(urdf, sizeof urdf, "%s/urdf/real/%s.urdf", FLEXMB_TEST_DATA, name);
  tmp_path(nofuse, sizeof nofuse, name, "_cli.urdf");
  tmp_path(yaml, sizeof yaml, name, "_cli.yaml");
  tmp_path(csv, sizeof csv, name, "_states.csv");
  tmp_path(out, sizeof out, name, "_eval.csv");
  const char *nf[] = {"fusestatic", "false", NULL};
  CHECK(write_stripped(urdf, nofuse, nf) == 0 && write_model(yaml, urdf, 0) == 0);
  mjModel *mj = mj_load(nofuse);
  if (mj)
    mj_refine_links(mj, urdf);
  fmb_model *fm = fmb_load(yaml, 0);
  CHECK(mj && fm);
  arm a = {0};
  if (mj && fm && arm_init(&a, name, 0, mj, fm) == 0) {
    double *mj_acc = calloc((size_t)(ROWS * mj->nv), sizeof(double));
    CHECK(write_states(&a, csv, ROWS, mj_acc) == 0);
    snprintf(cmd, sizeof cmd, "%s eval %s %s > %s", FLEXMB_CLI, yaml, csv, out);
    int rc = system(cmd);
    CHECK(rc == 0);
    double e = read_eval(&a, out, ROWS, mj_acc);
    printf("flexmb eval %s (fixed base, damping, random torques): %d states, acceleration "
           "error %.2e\n",
           name, ROWS, e);
    CHECK(e >= 0 && e <= ACC_TOL);
    free(mj_acc);
  }
  arm_free(&a);
  if (mj)
    mj_deleteModel(mj);
  fmb_model_free(fm);
}

static void remove_tmpdir(void) {
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  if (system(cmd) != 0)
    fprintf(stderr, "could not remove %s\n", tmpdir);
}

int main(void) {
  const char *t = getenv("TMPDIR");
  snprintf(tmpdir, sizeof tmpdir, "%s/fmb_urdf_mujoco_XXXXXX", t && *t ? t : "/tmp");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 1;
  }
  for (int k = 0; k < N_FILES; k++) {
    RUN_CASE(check_arm(urdf_files[k], 0));
    RUN_CASE(check_arm(urdf_files[k], 1));
  }
  RUN_CASE(check_cli_eval("kuka_iiwa14"));
  remove_tmpdir();
  TEST_MAIN_END();
}
