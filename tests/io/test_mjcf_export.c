/* src/io/mjcf_export.c: the MJCF of a model, loaded by MuJoCo (mj_loadXML), is the same
 * rigid system: MuJoCo's generalized accelerations (mj_forward, qacc) equal fmb_forward's on
 * random states with random hinge torques, to 1e-10 of their size. The free joint's state is
 * [r; quat(A_01)] and [ṙ; omega in the body frame]: from flexmb's Euler angles omega_0 =
 * N(Psi) Psi' (eq. 18) and omega_body = A_01^T omega_0, d/dt omega_body = A_01^T omega_0'
 * (A' = [omega_0]x A, so the A'^T omega_0 term is -A^T omega_0 x omega_0 = 0), with
 * omega_0' = N Psi'' + N' Psi'; from a quaternion hinge's rates omega_0 directly. */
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

/* A random state: hinge angles in [-pi, pi], base position in [-2, 2] m, Euler angles with
 * |beta| <= 1.2 (away from the singularity) or a random unit quaternion, rates in [-1, 1]. */
static void random_state(const fmb_model *fm, double *st, double *tau) {
  int nq = fmb_model_nq(fm), ny = fmb_model_ny(fm);
  memset(st, 0, sizeof(double) * (size_t)fmb_model_nstate(fm));
  for (int k = 0; k < nq; k++)
    st[k] = urand(-M_PI, M_PI);
  for (int k = 0; k < ny; k++)
    st[nq + k] = urand(-1, 1), tau[k] = urand(-10, 10);
  for (int j = 0; j < fmb_model_nhinge(fm); j++)
    if (fmb_model_hinge_type(fm, j) == FMB_HINGE_FREE) {
      double *y = st + fmb_model_hinge_qoff(fm, j);
      for (int r = 0; r < 3; r++)
        y[r] = urand(-2, 2);
      if (fmb_model_hinge_attitude(fm, j) == FMB_ATTITUDE_EULER)
        y[4] = urand(-1.2, 1.2);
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

/* Export fm, load it in MuJoCo, compare on 50 random states (reference path and default). */
static void check_agreement(const fmb_model *fm, const char *xml_path, const char *label) {
  mjModel *mm = export_and_load(fm, xml_path);
  CHECK(mm != NULL);
  if (!mm)
    return;
  CHECK(mm->nv == fmb_model_ny(fm));
  CHECK(mm->nbody - 1 == fmb_model_nbody(fm));
  CHECK(fabs(mj_getTotalmass(mm) - fmb_model_total_mass(fm)) <= 1e-12 * fmb_model_total_mass(fm));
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

int main(void) {
  RUN_CASE(test_scenario_model(MODELS "scenarios/V1.yaml", "V1"));
  RUN_CASE(test_scenario_model(MODELS "scenarios/V2.yaml", "V2"));
  RUN_CASE(test_flexible());
  RUN_CASE(test_damping_limits());
  RUN_CASE(test_bad_timestep());
  TEST_MAIN_END();
}
