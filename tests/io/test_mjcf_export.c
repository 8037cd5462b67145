/* src/io/mjcf_export.c: the MJCF of a model, loaded by MuJoCo (mj_loadXML), is the same
 * rigid system: MuJoCo's generalized accelerations (mj_forward, qacc) equal fmb_forward's on
 * random states with random hinge torques, to 1e-10 of their size: V1 and V2 (diagonal
 * inertias), and the URDF arm and real arms, fixed and on a free base, damped (products of
 * inertia, written in the export's principal axes, which MuJoCo keeps: read back). The free
 * joint's state is [r; quat(A_01)] and [ṙ; omega in the body frame]: from flexmb's Euler
 * angles omega_0 = N(Psi) Psi' (eq. 18) and omega_body = A_01^T omega_0, d/dt omega_body =
 * A_01^T omega_0' (A' = [omega_0]x A, so the A'^T omega_0 term is -A^T omega_0 x omega_0 = 0),
 * with omega_0' = N Psi'' + N' Psi'; from a quaternion hinge's rates omega_0 directly. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "flexmb/files.h"
#include "testutil.h"

#define MODELS FLEXMB_SOURCE_DIR "/models/"

static unsigned long long rng_state = 88172645463325252ULL;
static double urand(double lo, double hi) { /* xorshift64 */
  rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
  return lo + (hi - lo) * (double)(rng_state >> 11) / 9007199254740992.0;
}

typedef struct {
  const fmb_model *fm;
  const mjModel *mm;
  int jnt[64]; /* MuJoCo joint of hinge j */
  double *tau; /* [ny] random hinge torques */
} pair_t;

static int inputs(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)state, (void)wrench;
  const pair_t *p = user;
  memcpy(tau, p->tau, sizeof(double) * (size_t)fmb_model_ny(p->fm));
  return 0;
}

/* quaternion [w x y z] of a rotation matrix, via MuJoCo (row-major 3x3 as mjtNum[9]) */
static void mat2quat(const double A[9], double q[4]) {
  mju_mat2Quat(q, A);
}

/* N(Psi) of eq. 18 and its time derivative */
static void euler_N(const double *y, const double *yd, double N[9], double Nd[9]) {
  double ca = cos(y[3]), sa = sin(y[3]), cb = cos(y[4]), sb = sin(y[4]);
  double n[9] = {1, 0, sb, 0, ca, -sa * cb, 0, sa, ca * cb};
  double nd[9] = {0, 0,           cb * yd[4],
                  0, -sa * yd[3], -ca * cb * yd[3] + sa * sb * yd[4],
                  0, ca * yd[3],  -sa * cb * yd[3] - ca * sb * yd[4]};
  memcpy(N, n, sizeof n), memcpy(Nd, nd, sizeof nd);
}

static void mulT(const double A[9], const double v[3], double out[3]) { /* A^T v */
  for (int r = 0; r < 3; r++)
    out[r] = A[r] * v[0] + A[3 + r] * v[1] + A[6 + r] * v[2];
}
static void mul(const double A[9], const double v[3], double out[3]) {
  for (int r = 0; r < 3; r++)
    out[r] = A[3 * r] * v[0] + A[3 * r + 1] * v[1] + A[3 * r + 2] * v[2];
}

/* The free hinge j's qpos, qvel from flexmb's state (positions at qo, rates at yo) */
static void free_to_mj(const pair_t *p, int j, const double *st, double *qp, double *qv) {
  int nq = fmb_model_nq(p->fm), qo = fmb_model_hinge_qoff(p->fm, j);
  const double *y = st + qo, *yd = st + nq + fmb_model_hinge_yoff(p->fm, j);
  double A[9], w0[3], N[9], Nd[9];
  if (fmb_model_hinge_attitude(p->fm, j) == FMB_ATTITUDE_QUATERNION) {
    mju_quat2Mat(A, y + 3);
    memcpy(w0, yd + 3, sizeof w0);
  } else {
    fmb_euler_xyz_to_matrix(y + 3, A);
    euler_N(y, yd, N, Nd);
    mul(N, yd + 3, w0);
  }
  for (int r = 0; r < 3; r++)
    qp[r] = y[r], qv[r] = yd[r];
  mat2quat(A, qp + 3);
  mulT(A, w0, qv + 3);
}

static void state_to_mj(const pair_t *p, const double *st, mjData *md) {
  int nq = fmb_model_nq(p->fm);
  mju_zero(md->qfrc_applied, p->mm->nv);
  for (int j = 0; j < fmb_model_nhinge(p->fm); j++) {
    int id = p->jnt[j], yo = fmb_model_hinge_yoff(p->fm, j);
    double *qp = md->qpos + p->mm->jnt_qposadr[id], *qv = md->qvel + p->mm->jnt_dofadr[id];
    if (fmb_model_hinge_type(p->fm, j) == FMB_HINGE_FREE)
      free_to_mj(p, j, st, qp, qv);
    else {
      qp[0] = st[fmb_model_hinge_qoff(p->fm, j)], qv[0] = st[nq + yo];
      md->qfrc_applied[p->mm->jnt_dofadr[id]] = p->tau[yo];
    }
  }
}

/* flexmb's ÿ of hinge j in MuJoCo's qacc layout (the free joint: r'', d/dt omega_body) */
static void fmb_acc_as_mj(const pair_t *p, int j, const double *st, const double *ydd,
                          double out[6]) {
  int nq = fmb_model_nq(p->fm), yo = fmb_model_hinge_yoff(p->fm, j);
  if (fmb_model_hinge_type(p->fm, j) != FMB_HINGE_FREE) {
    out[0] = ydd[yo];
    return;
  }
  const double *y = st + fmb_model_hinge_qoff(p->fm, j), *yd = st + nq + yo, *a = ydd + yo;
  double A[9], wd[3], N[9], Nd[9], t1[3], t2[3];
  if (fmb_model_hinge_attitude(p->fm, j) == FMB_ATTITUDE_QUATERNION) {
    mju_quat2Mat(A, y + 3);
    memcpy(wd, a + 3, sizeof wd);
  } else {
    fmb_euler_xyz_to_matrix(y + 3, A);
    euler_N(y, yd, N, Nd);
    mul(N, a + 3, t1), mul(Nd, yd + 3, t2);
    for (int r = 0; r < 3; r++)
      wd[r] = t1[r] + t2[r];
  }
  for (int r = 0; r < 3; r++)
    out[r] = a[r];
  mulT(A, wd, out + 3);
}

/* The MJCF of fm written and loaded by MuJoCo from the file; NULL on failure (printed). */
static mjModel *export_and_load(const fmb_model *fm, const char *xml_path) {
  fmb_error err;
  fmb_mjcf_options o;
  fmb_mjcf_options_default(&o);
  if (fmb_mjcf_write(fm, xml_path, &o, &err) != FMB_OK) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
    return NULL;
  }
  char msg[1024] = "";
  mjModel *mm = mj_loadXML(xml_path, NULL, msg, sizeof msg);
  if (!mm)
    fprintf(stderr, "mj_loadXML(%s): %s\n", xml_path, msg);
  return mm;
}

/* MuJoCo's joint of each hinge, by name, of the matching type. */
static int map_joints(pair_t *p) {
  for (int j = 0; j < fmb_model_nhinge(p->fm); j++) {
    int id = mj_name2id(p->mm, mjOBJ_JOINT, fmb_model_hinge_name(p->fm, j));
    if (id < 0)
      return -1;
    int want = fmb_model_hinge_type(p->fm, j) == FMB_HINGE_FREE        ? mjJNT_FREE
               : fmb_model_hinge_type(p->fm, j) == FMB_HINGE_PRISMATIC ? mjJNT_SLIDE
                                                                       : mjJNT_HINGE;
    if (p->mm->jnt_type[id] != want)
      return -1;
    p->jnt[j] = id;
  }
  return 0;
}

/* A random state: hinge angles in [-pi, pi] (a hinge with limits: inside them, where
 * MuJoCo's limit constraints are inactive; flexmb does not enforce limits), base position in
 * [-2, 2] m, Euler angles with |beta| <= 1.2 (away from the singularity) or a random unit
 * quaternion, rates in [-1, 1]. */
static void random_state(const fmb_model *fm, double *st, double *tau) {
  int nq = fmb_model_nq(fm), ny = fmb_model_ny(fm);
  memset(st, 0, sizeof(double) * (size_t)fmb_model_nstate(fm));
  for (int k = 0; k < nq; k++)
    st[k] = urand(-M_PI, M_PI);
  for (int k = 0; k < ny; k++)
    st[nq + k] = urand(-1, 1), tau[k] = urand(-10, 10);
  for (int j = 0; j < fmb_model_nhinge(fm); j++) {
    double lo, hi;
    if (fmb_model_hinge_type(fm, j) != FMB_HINGE_FREE && fmb_model_hinge_limits(fm, j, &lo, &hi))
      st[fmb_model_hinge_qoff(fm, j)] = urand(lo, hi);
    if (fmb_model_hinge_type(fm, j) == FMB_HINGE_FREE) {
      double *y = st + fmb_model_hinge_qoff(fm, j);
      for (int r = 0; r < 3; r++)
        y[r] = urand(-2, 2);
      if (fmb_model_hinge_attitude(fm, j) == FMB_ATTITUDE_EULER)
        y[4] = urand(-1.2, 1.2);
    }
  }
  fmb_state_normalize_quats(fm, st);
}

/* Largest |qacc_mujoco - ÿ_flexmb| over nstates random states, relative to the largest
 * |qacc| of the same state; -1 if an evaluation failed. */
static double worst_relative(pair_t *p, mjData *md, fmb_data *d, int nstates) {
  const fmb_model *fm = p->fm;
  int ns = fmb_model_nstate(fm), nq = fmb_model_nq(fm);
  double *st = calloc((size_t)ns, sizeof(double)), *ds = calloc((size_t)ns, sizeof(double));
  double worst = 0;
  fmb_error err;
  for (int s = 0; s < nstates && worst >= 0; s++) {
    random_state(fm, st, p->tau);
    if (fmb_forward(fm, d, 0.0, st, ds, &err) != FMB_OK) {
      worst = -1;
      break;
    }
    state_to_mj(p, st, md);
    mj_forward(p->mm, md);
    double diff = 0, scale = 0, a[6];
    for (int j = 0; j < fmb_model_nhinge(fm); j++) {
      int da = p->mm->jnt_dofadr[p->jnt[j]],
          n = fmb_model_hinge_type(fm, j) == FMB_HINGE_FREE ? 6 : 1;
      fmb_acc_as_mj(p, j, st, ds + nq, a);
      for (int k = 0; k < n; k++) {
        diff = fmax(diff, fabs(a[k] - md->qacc[da + k]));
        scale = fmax(scale, fabs(md->qacc[da + k]));
      }
    }
    worst = fmax(worst, diff / scale);
  }
  free(st);
  free(ds);
  return worst;
}

/* MuJoCo keeps each body's inertia as principal moments body_inertia along the axes
 * body_iquat; rebuilt, R diag(body_inertia) R^T, it is flexmb's tensor about the centroid to
 * the rounding of the quaternion (the export's own principal axes, which MuJoCo takes as
 * they are), and a diagonal tensor stays on the body axes, exactly. The largest difference
 * relative to the tensor's largest element, over the bodies. */
static double inertia_difference(const fmb_model *fm, const mjModel *mm) {
  double worst = 0;
  for (int b = 0; b < fmb_model_nbody(fm); b++) {
    int id = mj_name2id(mm, mjOBJ_BODY, fmb_model_body_name(fm, b));
    CHECK(id > 0);
    if (id <= 0)
      continue;
    double I[9], R[9], T[9], D[9] = {0}, diff = 0, size = 0;
    fmb_model_body_inertia(fm, b, I);
    mju_quat2Mat(R, mm->body_iquat + 4 * id);
    for (int k = 0; k < 3; k++)
      D[4 * k] = mm->body_inertia[3 * id + k];
    mju_mulMatMatT(T, D, R, 3, 3, 3); /* T = R D R^T */
    mju_mulMatMat(D, R, T, 3, 3, 3);
    for (int k = 0; k < 9; k++)
      diff = fmax(diff, fabs(D[k] - I[k])), size = fmax(size, fabs(I[k]));
    worst = fmax(worst, diff / size);
    if (I[1] == 0 && I[2] == 0 && I[5] == 0) {
      CHECK(mm->body_iquat[4 * id] == 1 && mm->body_iquat[4 * id + 1] == 0 &&
            mm->body_iquat[4 * id + 2] == 0 && mm->body_iquat[4 * id + 3] == 0);
      for (int k = 0; k < 3; k++)
        CHECK(mm->body_inertia[3 * id + k] == I[4 * k]);
    }
  }
  return worst;
}

/* The numbers of attribute attr (k of them) in the text at p, up to the element's end. */
static int attr_numbers(const char *p, const char *attr, int k, double *v) {
  const char *end = strchr(p, '>'), *a = strstr(p, attr);
  if (!a || !end || a > end)
    return -1;
  char *q = (char *)a + strlen(attr);
  for (int i = 0; i < k; i++)
    v[i] = strtod(q, &q);
  return 0;
}

/* MuJoCo takes the export's principal axes as they are: body k's body_inertia is the k-th
 * <inertial>'s diaginertia, to the bit, and its body_iquat that quat (normalized by MuJoCo:
 * to rounding). The bodies are MuJoCo's in the order written (depth first). */
static void check_inertials_as_written(const fmb_model *fm, const mjModel *mm) {
  fmb_error err;
  char *text = fmb_mjcf_text(fm, NULL, &err);
  CHECK(text != NULL);
  int k = 1;
  for (const char *p = text ? strstr(text, "<inertial ") : NULL; p && k < mm->nbody;
       p = strstr(p + 1, "<inertial "), k++) {
    double q[4], d[3];
    CHECK(attr_numbers(p, "quat=\"", 4, q) == 0 && attr_numbers(p, "diaginertia=\"", 3, d) == 0);
    for (int r = 0; r < 3; r++)
      CHECK(mm->body_inertia[3 * k + r] == d[r]);
    for (int r = 0; r < 4; r++)
      CHECK(fabs(mm->body_iquat[4 * k + r] - q[r]) <= 2 * DBL_EPSILON);
  }
  CHECK(k == mm->nbody);
  free(text);
}

/* Export fm, load it in MuJoCo, compare on 50 random states (reference path and default). */
static void check_agreement(const fmb_model *fm, const char *xml_path, const char *label) {
  mjModel *mm = export_and_load(fm, xml_path);
  CHECK(mm != NULL);
  if (!mm)
    return;
  CHECK(mm->nv == fmb_model_ny(fm));
  CHECK(mm->nbody - 1 == fmb_model_nbody(fm));
  CHECK(fabs(mj_getTotalmass(mm) - fmb_model_total_mass(fm)) <= 1e-12 * fmb_model_total_mass(fm));
  double di = inertia_difference(fm, mm);
  printf("%s: MuJoCo's inertias against flexmb's: max relative difference %.3e\n", label, di);
  CHECK(di <= 10 * DBL_EPSILON); /* the rounding of quat(V), its normalization, R D R^T */
  check_inertials_as_written(fm, mm);
  double *tau = calloc((size_t)fmb_model_ny(fm), sizeof(double));
  pair_t p = {.fm = fm, .mm = mm, .tau = tau};
  CHECK(fmb_model_nhinge(fm) <= 64 && map_joints(&p) == 0);
  mjData *md = mj_makeData(mm);
  for (int path = 0; path < 2; path++) {
    fmb_options o;
    fmb_options_default(&o);
    if (path == 1)
      o.assembly = FMB_ASSEMBLY_JOURDAIN, o.solver = FMB_SOLVER_GAUSS;
    fmb_error err;
    fmb_data *d = fmb_data_create(fm, &o, &err);
    fmb_data_set_input(d, inputs, &p);
    double w = worst_relative(&p, md, d, 50);
    printf("%s (%s path): max |qacc - ydd| / max |qacc| over 50 random states = %.3e\n", label,
           path ? "reference" : "default", w);
    CHECK(w >= 0 && w <= 1e-10);
    fmb_data_free(d);
  }
  mj_deleteData(md);
  mj_deleteModel(mm);
  free(tau);
}

/* A scenario's model, with Euler angles, and with the free hinge's attitude a quaternion. */
static void test_scenario_model(const char *scenario, const char *tag) {
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load(scenario, &err);
  CHECK(sc != NULL);
  if (!sc)
    return;
  char xml[64], label[64];
  snprintf(xml, sizeof xml, "mjcf_%s.xml", tag);
  check_agreement(sc->model, xml, tag);
  fmb_model_spec *sp = fmb_model_spec_load(sc->model_file, &err);
  CHECK(sp != NULL);
  for (int j = 0; sp && j < sp->n_hinges; j++)
    if (sp->hinges[j].type == FMB_HINGE_FREE)
      sp->hinges[j].attitude = FMB_ATTITUDE_QUATERNION;
  fmb_model *mq = sp ? fmb_model_compile(sp, &err) : NULL;
  CHECK(mq != NULL);
  snprintf(xml, sizeof xml, "mjcf_%s_quat.xml", tag);
  snprintf(label, sizeof label, "%s, quaternion base", tag);
  if (mq)
    check_agreement(mq, xml, label);
  fmb_model_free(mq);
  fmb_model_spec_free(sp);
  fmb_scenario_free(sc);
}

/* ---- URDF arms: inertias with products of inertia ----------------------------------------- */

#define URDF_DATA FLEXMB_TEST_DATA "/urdf/"

/* The spacecraft B1 of the free-base arms (tests/io/test_urdf_mujoco.c's): 500 kg, products
 * of inertia ([Ixx, Iyy, Izz, Ixy, Ixz, Iyz]), the arm's root link at a turned mount. */
static const double base_mass = 500;
static const double base_inertia[6] = {410, 455, 362, 12.5, -8.25, 5.5};
static const double mount_xyz[3] = {0.6, -0.3, 0.9};
static const double mount_rpy[3] = {0.3, -0.5, 1.1};

/* The model file of an arm on B0 (free == 0) or on the free body B1, pointing at the URDF by
 * its absolute path. */
static int write_arm_model(const char *yaml, const char *urdf, int free) {
  FILE *fp = fopen(yaml, "w");
  if (!fp)
    return -1;
  fprintf(fp, "format: flexmb-model\nversion: 1\nname: mjcf_arm\n");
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

/* The model of yaml, every joint damped: a revolute or prismatic hinge without damping in its
 * file gets 0.25 (N m s or N s/m). */
static fmb_model *load_damped(const char *yaml) {
  fmb_error err;
  fmb_model_spec *sp = fmb_model_spec_load(yaml, &err);
  CHECK(sp != NULL);
  if (!sp)
    return NULL;
  for (int j = 0; j < sp->n_hinges; j++)
    if ((sp->hinges[j].type == FMB_HINGE_REVOLUTE || sp->hinges[j].type == FMB_HINGE_PRISMATIC) &&
        sp->hinges[j].damping == 0)
      sp->hinges[j].damping = 0.25;
  fmb_model *fm = fmb_model_compile(sp, &err);
  CHECK(fm != NULL);
  if (!fm) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  fmb_model_spec_free(sp);
  return fm;
}

/* The URDF arm (tests/data/urdf/arm.urdf: links with products of inertia) on B0 at a turned
 * origin, damped. */
static void test_urdf_arm(void) {
  fmb_model *fm = load_damped(URDF_DATA "arm_model.yaml");
  if (fm)
    check_agreement(fm, "mjcf_arm.xml", "arm.urdf, damped");
  fmb_model_free(fm);
}

/* A real arm (tests/data/urdf/real) on B0 or on the free spacecraft B1, damped. */
static void test_real_arm(const char *name, int free) {
  char urdf[1024], yaml[256], xml[256], label[256];
  snprintf(urdf, sizeof urdf, "%s/urdf/real/%s.urdf", FLEXMB_TEST_DATA, name);
  snprintf(yaml, sizeof yaml, "mjcf_%s_%s.yaml", name, free ? "free" : "fixed");
  snprintf(xml, sizeof xml, "mjcf_%s_%s.xml", name, free ? "free" : "fixed");
  snprintf(label, sizeof label, "%s, %s base, damped", name, free ? "free" : "fixed");
  CHECK(write_arm_model(yaml, urdf, free) == 0);
  fmb_model *fm = load_damped(yaml);
  if (fm)
    check_agreement(fm, xml, label);
  fmb_model_free(fm);
}

/* A flexible model exports as its rigid equivalent: MuJoCo's bodies have flexmb's masses and
 * centroids (a = 0), its joints the hinges' coordinates without the modal ones. */
static void test_flexible(void) {
  fmb_error err;
  fmb_model *fm = fmb_model_load(MODELS "post_impact_flex.yaml", &err);
  CHECK(fm != NULL);
  if (!fm)
    return;
  mjModel *mm = export_and_load(fm, "mjcf_flex.xml");
  CHECK(mm != NULL);
  int nmodes = 0;
  for (int b = 0; b < fmb_model_nbody(fm); b++)
    nmodes += fmb_model_body_nmodes(fm, b);
  CHECK(nmodes > 0);
  if (mm) {
    CHECK(mm->nv == fmb_model_ny(fm) - nmodes);
    for (int b = 0; b < fmb_model_nbody(fm); b++) {
      int id = mj_name2id(mm, mjOBJ_BODY, fmb_model_body_name(fm, b));
      double c[3];
      fmb_model_body_com(fm, b, c);
      CHECK(id > 0);
      if (id > 0) {
        CHECK_NEAR(mm->body_mass[id], fmb_model_body_mass(fm, b),
                   1e-12 * fmb_model_body_mass(fm, b));
        for (int r = 0; r < 3; r++)
          CHECK_NEAR(mm->body_ipos[3 * id + r], c[r], 1e-12);
      }
    }
  }
  mj_deleteModel(mm);
  fmb_model_free(fm);
}

/* Damping and limits reach MuJoCo's joints (damping=, range= limited="true"). */
static void test_damping_limits(void) {
  fmb_error err;
  fmb_model_spec *sp = fmb_model_spec_load(MODELS "pre_impact_rigid.yaml", &err);
  CHECK(sp != NULL);
  if (!sp)
    return;
  int k = -1;
  for (int j = 0; j < sp->n_hinges; j++)
    if (!strcmp(sp->hinges[j].name, "H5"))
      k = j;
  CHECK(k >= 0);
  if (k >= 0)
    sp->hinges[k].damping = 0.75, sp->hinges[k].has_limits = 1, sp->hinges[k].lower = -1.5,
    sp->hinges[k].upper = 2.25;
  fmb_model *fm = fmb_model_compile(sp, &err);
  CHECK(fm != NULL);
  mjModel *mm = fm ? export_and_load(fm, "mjcf_limits.xml") : NULL;
  CHECK(mm != NULL);
  if (mm) {
    int id = mj_name2id(mm, mjOBJ_JOINT, "H5"), other = mj_name2id(mm, mjOBJ_JOINT, "H6");
    CHECK(id >= 0 && other >= 0);
    CHECK(mm->dof_damping[mm->jnt_dofadr[id]] == 0.75);
    CHECK(mm->jnt_limited[id] == 1);
    CHECK(mm->jnt_range[2 * id] == -1.5 && mm->jnt_range[2 * id + 1] == 2.25);
    CHECK(mm->jnt_limited[other] == 0 && mm->dof_damping[mm->jnt_dofadr[other]] == 0);
  }
  mj_deleteModel(mm);
  fmb_model_free(fm);
  fmb_model_spec_free(sp);
}

static void test_bad_timestep(void) {
  fmb_error err;
  fmb_model *fm = fmb_model_load(MODELS "pre_impact_rigid.yaml", &err);
  fmb_mjcf_options o;
  fmb_mjcf_options_default(&o);
  o.timestep = 0;
  CHECK(fm && fmb_mjcf_text(fm, &o, &err) == NULL && err.status == FMB_ERR_INPUT);
  o.timestep = 1e-3;
  CHECK(fm && fmb_mjcf_write(fm, "no_such_dir/x.xml", &o, &err) == FMB_ERR_IO);
  fmb_model_free(fm);
}

/* ---- geometry ---------------------------------------------------------------------------- */

typedef struct {
  int n;
  fmb_error w[8];
} warnings_t;
static void keep_warning(const fmb_error *w, void *user) {
  warnings_t *ws = user;
  if (ws->n < 8)
    ws->w[ws->n] = *w;
  ws->n++;
}

static mjModel *export_warn(const fmb_model *fm, const char *xml, warnings_t *ws) {
  fmb_error err;
  fmb_mjcf_options o;
  fmb_mjcf_options_default(&o);
  o.warn = keep_warning, o.warn_user = ws;
  CHECK(fmb_mjcf_write(fm, xml, &o, &err) == FMB_OK);
  char msg[1024] = "";
  mjModel *mm = mj_loadXML(xml, NULL, msg, sizeof msg);
  if (!mm)
    fprintf(stderr, "mj_loadXML(%s): %s\n", xml, msg);
  return mm;
}

/* MuJoCo's geom of flexmb geom k (named BODY_gK) is its shape: type, MuJoCo's half sizes,
 * pose in the body frame, the body, no mass and no contact, group 2 (visual) or 3. */
static void check_geom(const fmb_model *fm, const mjModel *mm, int k) {
  const fmb_geom *g = fmb_model_geom(fm, k);
  char name[FMB_NAME_MAX + 16];
  snprintf(name, sizeof name, "%s_g%d", g->body, k);
  int id = mj_name2id(mm, mjOBJ_GEOM, name);
  CHECK(id >= 0);
  if (id < 0)
    return;
  static const int type[] = {mjGEOM_BOX, mjGEOM_CYLINDER, mjGEOM_SPHERE, mjGEOM_MESH};
  double half[3] = {0.5 * g->size[0], 0.5 * g->size[1], 0.5 * g->size[2]}, q[4];
  const double want[3][3] = {{half[0], half[1], half[2]}, {g->size[0], half[1]}, {g->size[0]}};
  int b = fmb_model_geom_body(fm, k);
  CHECK(mm->geom_type[id] == type[g->kind]);
  CHECK(mm->geom_bodyid[id] ==
        (b < 0 ? 0 : mj_name2id(mm, mjOBJ_BODY, fmb_model_body_name(fm, b))));
  for (int r = 0; g->kind != FMB_GEOM_MESH && r < 3 - (int)g->kind; r++)
    CHECK_NEAR(mm->geom_size[3 * id + r], want[g->kind][r], 1e-15);
  mju_mat2Quat(q, g->R);
  for (int r = 0; g->kind != FMB_GEOM_MESH && r < 3; r++)
    CHECK_NEAR(mm->geom_pos[3 * id + r], g->pos[r], 1e-15);
  double dot = 0; /* q and -q are one rotation */
  for (int r = 0; g->kind != FMB_GEOM_MESH && r < 4; r++)
    dot += q[r] * mm->geom_quat[4 * id + r];
  CHECK(g->kind == FMB_GEOM_MESH || fabs(fabs(dot) - 1) < 1e-14);
  CHECK(mm->geom_contype[id] == 0 && mm->geom_conaffinity[id] == 0);
  CHECK(mm->geom_group[id] == (g->collision ? 3 : 2));
  for (int r = 0; g->rgba[3] > 0 && r < 4; r++)
    CHECK(mm->geom_rgba[4 * id + r] == (float)g->rgba[r]);
}

/* MuJoCo's qacc of two models of one system on the same random states: the largest
 * difference relative to the largest |qacc|. */
static double qacc_difference(const mjModel *a, const mjModel *b) {
  CHECK(a->nq == b->nq && a->nv == b->nv);
  mjData *da = mj_makeData(a), *db = mj_makeData(b);
  double worst = 0;
  for (int s = 0; s < 20; s++) {
    for (int k = 0; k < a->nq; k++)
      da->qpos[k] = db->qpos[k] = urand(-M_PI, M_PI);
    for (int k = 0; k < a->nv; k++)
      da->qvel[k] = db->qvel[k] = urand(-1, 1),
      da->qfrc_applied[k] = db->qfrc_applied[k] = urand(-10, 10);
    mj_forward(a, da), mj_forward(b, db);
    double diff = 0, scale = 0;
    for (int k = 0; k < a->nv; k++)
      diff = fmax(diff, fabs(da->qacc[k] - db->qacc[k])), scale = fmax(scale, fabs(da->qacc[k]));
    worst = fmax(worst, diff / scale);
  }
  mj_deleteData(da), mj_deleteData(db);
  return worst;
}

/* The URDF arm (boxes, cylinders, a sphere, a package:// mesh; a box on its root link, which
 * is welded to B0, and one on a link welded to another): every shape but the mesh is a MuJoCo
 * geom of its size and pose; the mesh is skipped with a warning at its URDF line, its body
 * keeps the inertia-box site; MuJoCo's bodies and accelerations are those of the export
 * without geometry, exactly (the geoms are massless). */
static void test_urdf_geometry(void) {
  fmb_error err;
  fmb_model_spec *sp = fmb_model_spec_load(URDF_DATA "arm_model.yaml", &err);
  CHECK(sp != NULL);
  if (!sp)
    return;
  fmb_model *fm = fmb_model_compile(sp, &err);
  int ng = sp->n_geoms;
  sp->n_geoms = 0; /* the same model without its geometry */
  fmb_model *bare = fmb_model_compile(sp, &err);
  sp->n_geoms = ng;
  CHECK(fm != NULL && bare != NULL);
  if (!fm || !bare)
    goto done;
  warnings_t ws = {0};
  mjModel *mm = export_warn(fm, "mjcf_arm_geom.xml", &ws);
  mjModel *mb = export_and_load(bare, "mjcf_arm_bare.xml");
  CHECK(mm != NULL && mb != NULL);
  int nmesh = 0, world = 0;
  for (int k = 0; k < fmb_model_ngeom(fm); k++)
    nmesh += fmb_model_geom(fm, k)->kind == FMB_GEOM_MESH, world += fmb_model_geom_body(fm, k) < 0;
  CHECK(fmb_model_ngeom(fm) == 6 && nmesh == 1 && world == 1);
  CHECK(ws.n == 1);
  if (ws.n == 1) {
    CHECK(ws.w[0].status == FMB_OK && ws.w[0].line == 42 && strstr(ws.w[0].file, "arm.urdf"));
    CHECK(strstr(ws.w[0].msg, "package://arm/meshes/link2.stl") != NULL);
    CHECK(strstr(ws.w[0].msg, "ROS package") != NULL);
  }
  if (mm && mb) {
    CHECK(mm->ngeom == fmb_model_ngeom(fm) - nmesh && mb->ngeom == 0);
    for (int k = 0; k < fmb_model_ngeom(fm); k++)
      if (fmb_model_geom(fm, k)->kind != FMB_GEOM_MESH)
        check_geom(fm, mm, k);
    CHECK(mm->nsite == 1 && mj_name2id(mm, mjOBJ_SITE, "link2_box") >= 0);
    CHECK(mb->nsite == fmb_model_nbody(fm));
    for (int b = 0; b < mm->nbody; b++) {
      CHECK(mm->body_mass[b] == mb->body_mass[b]);
      for (int r = 0; r < 3; r++)
        CHECK(mm->body_inertia[3 * b + r] == mb->body_inertia[3 * b + r]);
    }
    double d = qacc_difference(mm, mb);
    printf("arm with and without geometry: max |qacc difference| / max |qacc| = %.3e\n", d);
    CHECK(d == 0);
  }
  mj_deleteModel(mm);
  mj_deleteModel(mb);
done:
  fmb_model_free(fm);
  fmb_model_free(bare);
  fmb_model_spec_free(sp);
}

/* A mesh whose file is beside the URDF is a MuJoCo mesh (scaled: its vertices are twice the
 * file's); one whose file is missing is skipped with a warning naming it. */
static void test_mesh_files(void) {
  fmb_error err;
  fmb_model *fm = fmb_model_load(URDF_DATA "mesh_link_model.yaml", &err);
  CHECK(fm != NULL);
  if (!fm)
    return;
  warnings_t ws = {0};
  mjModel *mm = export_warn(fm, "mjcf_mesh.xml", &ws);
  CHECK(mm != NULL);
  CHECK(ws.n == 1 && ws.w[0].line == 19 && strstr(ws.w[0].msg, "meshes/missing.stl") &&
        strstr(ws.w[0].msg, "no file"));
  if (mm) {
    CHECK(mm->nmesh == 1 && mm->ngeom == 1 && mm->geom_type[0] == mjGEOM_MESH);
    CHECK(mm->geom_dataid[0] == 0 && mm->mesh_vertnum[0] >= 4);
    /* MuJoCo moves a mesh to its centroid and principal axes; its diameter stays: the
     * tetrahedron's longest edge, 0.1 sqrt(2) m in the file, scaled by 2 */
    double diam = 0;
    const float *vert = mm->mesh_vert + 3 * mm->mesh_vertadr[0];
    for (int u = 0; u < mm->mesh_vertnum[0]; u++)
      for (int v = 0; v < u; v++) {
        double d2 = 0;
        for (int r = 0; r < 3; r++)
          d2 += ((double)vert[3 * u + r] - vert[3 * v + r]) *
                ((double)vert[3 * u + r] - vert[3 * v + r]);
        diam = fmax(diam, sqrt(d2));
      }
    CHECK_NEAR(diam, 0.2 * sqrt(2.0), 1e-6);
    CHECK(mm->geom_contype[0] == 0 && mm->geom_group[0] == 2 && mm->nsite == 0);
    CHECK(fabs(mm->body_mass[1] - 1.0) < 1e-15);
  }
  mj_deleteModel(mm);
  fmb_model_free(fm);
}

int main(void) {
  RUN_CASE(test_scenario_model(MODELS "scenarios/V1.yaml", "V1"));
  RUN_CASE(test_scenario_model(MODELS "scenarios/V2.yaml", "V2"));
  RUN_CASE(test_urdf_arm());
  RUN_CASE(test_real_arm("kuka_iiwa14", 0));
  RUN_CASE(test_real_arm("kuka_iiwa14", 1));
  RUN_CASE(test_real_arm("franka_panda_arm", 0));
  RUN_CASE(test_real_arm("franka_panda_arm", 1));
  RUN_CASE(test_real_arm("ur5", 0));
  RUN_CASE(test_real_arm("ur5", 1));
  RUN_CASE(test_real_arm("kinova_jaco_j2s7s300_arm", 0));
  RUN_CASE(test_real_arm("kinova_jaco_j2s7s300_arm", 1));
  RUN_CASE(test_flexible());
  RUN_CASE(test_damping_limits());
  RUN_CASE(test_bad_timestep());
  RUN_CASE(test_urdf_geometry());
  RUN_CASE(test_mesh_files());
  TEST_MAIN_END();
}
