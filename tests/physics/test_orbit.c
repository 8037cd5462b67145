/* The orbit environment (src/engine/orbit.c, docs/gnc.md) against references that share none
 * of its code:
 *  - a rigid body in orbit against an independent Newton-Euler integration of the tidal field
 *    (centroid force m n^2 G r_c, torque 3 n^2 R x (J R) in body axes, quaternion attitude,
 *    RK4), position and attitude within 1e-7 over 3,000 s;
 *  - the Clohessy-Wiltshire closed form of a body released off the orbit's origin, in the
 *    lvlh_ columns;
 *  - the pitch libration period of a rigid body against n sqrt(3 (B - A) / C);
 *  - the work-energy balance with the tidal work on the post-impact flexible model, the health
 *    monitor silent on a correct run and stopping one whose work is lost;
 *  - a flexible body's tidal generalized force against a node-by-node sum over its modal
 *    file's nodes and lumped masses; the three computational paths agreeing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/model_internal.h"
#include "engine/orbit.h"
#include "flexmb/files.h"
#include "flexmb/run.h"
#include "testmodels.h"
#include "testutil.h"

#define N_ORBIT 0.0011

static fmb_model *model_text(const char *name, const char *text) {
  FILE *fp = fopen(name, "w");
  if (!fp)
    return NULL;
  fputs(text, fp);
  fclose(fp);
  fmb_error err;
  fmb_model *m = fmb_model_load(name, &err);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  return m;
}

/* one rigid body on a free quaternion hinge: centroid off its frame, products of inertia */
static const char *body_yaml = "format: flexmb-model\nversion: 1\nname: orbiter\nbodies:\n"
                               "  - name: B1\n    mass: 250\n"
                               "    inertia: [120, 310, 360, 8, -5, 3]\n"
                               "    com: [0.3, -0.2, 0.1]\n"
                               "hinges:\n  - {name: H1, type: free, parent: B0, child: B1, "
                               "attitude: quaternion}\n";

static fmb_data *orbit_data(const fmb_model *m, double n, fmb_assembly_kind assembly) {
  fmb_options opt;
  fmb_options_default(&opt);
  opt.orbit_mean_motion = n;
  opt.assembly = assembly;
  fmb_error err;
  return fmb_data_create(m, &opt, &err);
}

/* ---------------------------------------------------------------------------------------
 * The independent reference: Newton-Euler of one rigid body in the tidal field
 * ------------------------------------------------------------------------------------- */

typedef struct ref_body {
  double n, mass, I[9]; /* inertia about the centroid, body axes */
} ref_body;

/* A of the unit quaternion (w, x, y, z): body components to inertial */
static void ref_quat_matrix(const double *q, double *A) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  A[0] = 1 - 2 * (y * y + z * z), A[1] = 2 * (x * y - w * z), A[2] = 2 * (x * z + w * y);
  A[3] = 2 * (x * y + w * z), A[4] = 1 - 2 * (x * x + z * z), A[5] = 2 * (y * z - w * x);
  A[6] = 2 * (x * z - w * y), A[7] = 2 * (y * z + w * x), A[8] = 1 - 2 * (x * x + y * y);
}

static void mulv(double *r, const double *A, const double *x) {
  for (int i = 0; i < 3; i++)
    r[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}
static void tmulv(double *r, const double *A, const double *x) {
  for (int i = 0; i < 3; i++)
    r[i] = A[i] * x[0] + A[3 + i] * x[1] + A[6 + i] * x[2];
}
static void cross(double *r, const double *a, const double *b) {
  double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  memcpy(r, t, sizeof t);
}

/* the 3 x 3 inverse (the inertia is positive definite) */
static void inv3(const double *a, double *r) {
  double det = a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
               a[2] * (a[3] * a[7] - a[4] * a[6]);
  r[0] = (a[4] * a[8] - a[5] * a[7]) / det, r[1] = (a[2] * a[7] - a[1] * a[8]) / det;
  r[2] = (a[1] * a[5] - a[2] * a[4]) / det, r[3] = (a[5] * a[6] - a[3] * a[8]) / det;
  r[4] = (a[0] * a[8] - a[2] * a[6]) / det, r[5] = (a[2] * a[3] - a[0] * a[5]) / det;
  r[6] = (a[3] * a[7] - a[4] * a[6]) / det, r[7] = (a[1] * a[6] - a[0] * a[7]) / det;
  r[8] = (a[0] * a[4] - a[1] * a[3]) / det;
}

/* x = [r_c (3), v_c (3), q (4), omega in body axes (3)] */
static void ref_rhs(const ref_body *b, double t, const double *x, double *dx) {
  double R[3] = {cos(b->n * t), sin(b->n * t), 0}, n2 = b->n * b->n;
  double rR = 3 * (R[0] * x[0] + R[1] * x[1] + R[2] * x[2]);
  for (int k = 0; k < 3; k++) {
    dx[k] = x[3 + k];
    dx[3 + k] = n2 * (rR * R[k] - x[k]);
  }
  const double *q = x + 6, *w = x + 10;
  dx[6] = -0.5 * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]); /* q' = 1/2 q (0, w_body) */
  dx[7] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
  dx[8] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
  dx[9] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
  double A[9], Rb[3], IR[3], tq[3], Iw[3], gyr[3], Iinv[9], rhs[3];
  double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  double qu[4] = {q[0] / qn, q[1] / qn, q[2] / qn, q[3] / qn};
  ref_quat_matrix(qu, A);
  tmulv(Rb, A, R);
  mulv(IR, b->I, Rb);
  cross(tq, Rb, IR); /* gravity-gradient torque / (3 n^2), body axes */
  mulv(Iw, b->I, w);
  cross(gyr, w, Iw);
  for (int k = 0; k < 3; k++)
    rhs[k] = 3 * n2 * tq[k] - gyr[k];
  inv3(b->I, Iinv);
  mulv(dx + 10, Iinv, rhs);
}

static void ref_rk4(const ref_body *b, double t, double h, double *x) {
  double k1[13], k2[13], k3[13], k4[13], y[13];
  ref_rhs(b, t, x, k1);
  for (int i = 0; i < 13; i++)
    y[i] = x[i] + 0.5 * h * k1[i];
  ref_rhs(b, t + 0.5 * h, y, k2);
  for (int i = 0; i < 13; i++)
    y[i] = x[i] + 0.5 * h * k2[i];
  ref_rhs(b, t + 0.5 * h, y, k3);
  for (int i = 0; i < 13; i++)
    y[i] = x[i] + h * k3[i];
  ref_rhs(b, t + h, y, k4);
  for (int i = 0; i < 13; i++)
    x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  double qn = sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
  for (int i = 6; i < 10; i++)
    x[i] /= qn;
}

/* the largest difference of two rotation matrices' entries */
static double attitude_diff(const double *A, const double *B) {
  double e = 0;
  for (int k = 0; k < 9; k++)
    e = fmax(e, fabs(A[k] - B[k]));
  return e;
}

/* flexmb's body: centroid r + A c and attitude A at d's state */
static void flexmb_pose(const fmb_model *m, fmb_data *d, double *rc, double *A) {
  fmb_outputs o;
  fmb_error err;
  fmb_outputs_eval(m, d, &o, &err);
  double r[3], c[3], Ac[3];
  fmb_data_body_pose(d, 0, r, A);
  fmb_model_body_com(m, 0, c);
  mulv(Ac, A, c);
  for (int k = 0; k < 3; k++)
    rc[k] = r[k] + Ac[k];
}

/* (1) 3,000 s of a tumbling, librating body, flexmb (RK4 at 0.05 s, every path) against the
 * reference (RK4 at 0.01 s): centroid and attitude within 1e-7; without the field the
 * attitude ends radians away, so the check sees the torque. */
static void test_rigid_vs_independent(fmb_assembly_kind assembly) {
  fmb_model *m = model_text("orbit_body.yaml", body_yaml);
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = orbit_data(m, N_ORBIT, assembly);
  double *s = fmb_data_state(d);
  int nq = fmb_model_nq(m);
  double r0[3] = {40, -25, 12}, v0[3] = {0.01, -0.03, 0.004};
  double q0[4] = {cos(0.4), sin(0.4) * 0.6, sin(0.4) * 0.0, sin(0.4) * 0.8};
  double w0[3] = {0.0004, -0.0007, 0.0021}; /* inertial */
  memcpy(s, r0, sizeof r0);
  memcpy(s + 3, q0, sizeof q0);
  memcpy(s + nq, v0, sizeof v0);
  memcpy(s + nq + 3, w0, sizeof w0);
  ref_body rb = {N_ORBIT, fmb_model_body_mass(m, 0), {0}};
  fmb_model_body_inertia(m, 0, rb.I);
  double A0[9], Aref[9], c[3], Ac[3], wAc[3], x[13];
  fmb_quat_to_matrix(q0, A0);
  ref_quat_matrix(q0, Aref);
  CHECK(attitude_diff(A0, Aref) < 1e-15); /* the same quaternion convention */
  fmb_model_body_com(m, 0, c);
  mulv(Ac, A0, c);
  cross(wAc, w0, Ac);
  for (int k = 0; k < 3; k++)
    x[k] = r0[k] + Ac[k], x[3 + k] = v0[k] + wAc[k];
  memcpy(x + 6, q0, sizeof q0);
  tmulv(x + 10, A0, w0);
  /* the torque-free attitude, for the size of what the field does */
  double xf[13];
  memcpy(xf, x, sizeof xf);
  ref_body free_b = rb;
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_RK4, fmb_model_nstate(m));
  fmb_error err;
  double h = 0.05, href = 0.01, t = 0, epos = 0, eatt = 0, field_turn = 0;
  int nsteps = 60000, ok = 1;
  for (int k = 1; k <= nsteps && ok; k++) {
    ok = fmb_step(m, d, st, h, &err) == FMB_OK;
    for (int i = 0; i < 5; i++, t += href) {
      ref_rk4(&rb, t, href, x);
      free_b.n = 0; /* no torque, no force */
      ref_rk4(&free_b, t, href, xf);
    }
    t = k * h;
    if (k % 200 == 0) {
      double rc[3], A[9], Ar[9], Af[9];
      flexmb_pose(m, d, rc, A);
      ref_quat_matrix(x + 6, Ar);
      ref_quat_matrix(xf + 6, Af);
      for (int i = 0; i < 3; i++)
        epos = fmax(epos, fabs(rc[i] - x[i]));
      eatt = fmax(eatt, attitude_diff(A, Ar));
      field_turn = fmax(field_turn, attitude_diff(Af, Ar));
    }
  }
  CHECK(ok);
  printf("rigid body in orbit, assembly %d, 3000 s: centroid within %.3g m, attitude within %.3g; "
         "the field turns it by %.3g (matrix entries) from the torque-free motion\n",
         (int)assembly, epos, eatt, field_turn);
  CHECK(epos < 1e-7);
  CHECK(eatt < 1e-7);
  CHECK(field_turn > 0.5);
  fmb_stepper_free(st);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* ---------------------------------------------------------------------------------------
 * (2) Clohessy-Wiltshire
 * ------------------------------------------------------------------------------------- */

static void cw(double n, double t, const double *x0, const double *v0, double *x) {
  double c = cos(n * t), s = sin(n * t);
  x[0] = (4 - 3 * c) * x0[0] + s / n * v0[0] + 2 / n * (1 - c) * v0[1];
  x[1] =
      6 * (s - n * t) * x0[0] + x0[1] - 2 / n * (1 - c) * v0[0] + (4 * s - 3 * n * t) / n * v0[1];
  x[2] = x0[2] * c + v0[2] / n * s;
}

static void test_clohessy_wiltshire(void) {
  fmb_model *m = model_text("orbit_point.yaml",
                            "format: flexmb-model\nversion: 1\nname: point\nbodies:\n"
                            "  - {name: B1, mass: 10, inertia: [1, 1, 1]}\n"
                            "hinges:\n  - {name: H1, type: free, parent: B0, child: B1}\n");
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = orbit_data(m, N_ORBIT, FMB_ASSEMBLY_ARTICULATED);
  double *s = fmb_data_state(d);
  int nq = fmb_model_nq(m);
  /* released in LVLH at x0 with LVLH velocity v0; LVLH turns at n about z: the B0 velocity
   * is v0 + n z x x0 (at t = 0 the frames coincide) */
  double x0[3] = {20, -35, 8}, v0[3] = {0.004, -0.012, 0.003};
  memcpy(s, x0, sizeof x0);
  s[nq] = v0[0] - N_ORBIT * x0[1];
  s[nq + 1] = v0[1] + N_ORBIT * x0[0];
  s[nq + 2] = v0[2];
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_RK4, fmb_model_nstate(m));
  fmb_error err;
  double h = 0.1, e = 0, drift = 0;
  int ok = 1;
  static const char *col[3] = {"lvlh_base_x", "lvlh_base_y", "lvlh_base_z"};
  for (int k = 1; k <= 30000 && ok; k++) {
    ok = fmb_step(m, d, st, h, &err) == FMB_OK;
    if (k % 500)
      continue;
    double xc[3];
    cw(N_ORBIT, k * h, x0, v0, xc);
    for (int i = 0; i < 3; i++) {
      double v = 0;
      ok &= fmb_column_value(m, d, col[i], &v, &err) == FMB_OK;
      e = fmax(e, fabs(v - xc[i]));
    }
    drift = fmax(drift, fabs(xc[1] - x0[1]));
  }
  CHECK(ok);
  printf("Clohessy-Wiltshire, 3000 s: lvlh_base_x/y/z within %.3g m of the closed form (the "
         "along-track drift reaches %.4g m)\n",
         e, drift);
  CHECK(e < 1e-7);
  CHECK(drift > 100);
  fmb_stepper_free(st);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* ---------------------------------------------------------------------------------------
 * (3) pitch libration
 * ------------------------------------------------------------------------------------- */

static void test_pitch_libration(void) {
  /* principal axes along B1's: A = 100 (x, radial at rest), B = 300 (y), C = 350 (z) */
  fmb_model *m =
      model_text("orbit_librate.yaml", "format: flexmb-model\nversion: 1\nname: librate\nbodies:\n"
                                       "  - {name: B1, mass: 80, inertia: [100, 300, 350]}\n"
                                       "hinges:\n  - {name: H1, type: free, parent: B0, child: B1, "
                                       "attitude: quaternion}\n");
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = orbit_data(m, N_ORBIT, FMB_ASSEMBLY_ARTICULATED);
  double *s = fmb_data_state(d), th0 = 0.01;
  int nq = fmb_model_nq(m);
  s[3] = cos(th0 / 2), s[6] = sin(th0 / 2); /* pitched th0 about the orbit normal */
  s[nq + 5] = N_ORBIT;                      /* turning with LVLH */
  fmb_orbit_info info;
  fmb_error err;
  CHECK(fmb_orbit_libration(m, d, N_ORBIT, &info, &err) == FMB_OK);
  double expect = N_ORBIT * sqrt(3.0 * (300 - 100) / 350.0);
  CHECK_NEAR(info.pitch_omega, expect, 1e-6 * expect);
  CHECK_NEAR(info.period, 2 * 3.14159265358979323846 / N_ORBIT, 1e-9);
  CHECK(info.decoupled);
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_RK4, fmb_model_nstate(m));
  double h = 1.0, prev = th0, tcross[8];
  int nc = 0, ok = 1;
  for (int k = 1; k <= 15000 && ok && nc < 8; k++) {
    ok = fmb_step(m, d, st, h, &err) == FMB_OK;
    double g = 0;
    ok &= fmb_column_value(m, d, "lvlh_base_gamma", &g, &err) == FMB_OK;
    if ((prev > 0) != (g > 0)) /* a zero of the pitch, linearly interpolated */
      tcross[nc++] = (k - 1) * h + h * prev / (prev - g);
    prev = g;
  }
  CHECK(ok);
  CHECK(nc >= 5);
  if (nc >= 5) {
    double period = (tcross[4] - tcross[0]) / 2; /* two periods between zeros 0 and 4 */
    double want = 2 * 3.14159265358979323846 / expect;
    printf("pitch libration: period %.6f s against 2 pi / (n sqrt(3 (B - A) / C)) = %.6f s "
           "(relative %.3g)\n",
           period, want, fabs(period - want) / want);
    CHECK(fabs(period - want) < 1e-4 * want);
  }
  fmb_stepper_free(st);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* ---------------------------------------------------------------------------------------
 * (4) work-energy balance and the health monitor on the post-impact flexible model
 * ------------------------------------------------------------------------------------- */

/* Runs the post-impact flexible model 1 km out radially for t s with a joint torque held;
 * lose: the work accumulator is zeroed after every step (a run that drops the tidal work). */
static fmb_status flex_orbit_run(double n, double h, double t_end, int lose, double *de,
                                 int *warnings, fmb_error *err) {
  fmb_model *m = tm_load("models/post_impact_flex.yaml");
  if (!m)
    return FMB_ERR_IO;
  fmb_data *d = orbit_data(m, n, FMB_ASSEMBLY_ARTICULATED);
  double *s = fmb_data_state(d);
  int nq = fmb_model_nq(m), ny = fmb_model_ny(m);
  s[0] = 1000; /* x1: 1 km radially out, at rest in B0: the field pulls it away */
  s[fmb_model_find_coord(m, "theta2")] = 1.2;
  fmb_data_ctrl(d)[fmb_model_find_coord(m, "theta2")] = 20.0;
  fmb_data_set_health(d, NULL);
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  fmb_status rc = FMB_OK;
  for (long k = 1; k * h <= t_end + 1e-9 && rc == FMB_OK; k++) {
    rc = fmb_step(m, d, st, h, err);
    if (lose) /* the input work (the ctrl torque's and the field's) lost */
      s[nq + ny] = 0;
  }
  fmb_health_report rep;
  fmb_data_health(d, &rep);
  *de = rep.energy_drift;
  *warnings = rep.warnings;
  CHECK(rep.momentum_checked == !(n > 0)); /* an orbit is no free-floating system */
  fmb_stepper_free(st);
  fmb_data_free(d);
  fmb_model_free(m);
  return rc;
}

static void test_flexible_energy_balance(void) {
  fmb_error err;
  double de, de2, de0;
  int warnings, w2;
  fmb_status rc = flex_orbit_run(N_ORBIT, 0.005, 10.0, 0, &de, &warnings, &err);
  if (rc != FMB_OK) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  CHECK(rc == FMB_OK);
  CHECK(warnings == 0);
  /* to the integrator's accuracy: Gill is of order 4, so half the step leaves 1/16 of the
   * drift; and the same run without the orbit drifts alike */
  CHECK(flex_orbit_run(N_ORBIT, 0.0025, 10.0, 0, &de2, &w2, &err) == FMB_OK);
  CHECK(flex_orbit_run(0, 0.005, 10.0, 0, &de0, &w2, &err) == FMB_OK);
  printf("post-impact flexible model in orbit, 10 s: work-energy balance with the tidal work "
         "kept to %.3g of the energy scale at dt = 0.005 s, %.3g at 0.0025 s (ratio %.3g), "
         "%.3g without the orbit; %d warnings\n",
         de, de2, de / de2, de0, warnings);
  CHECK(de / de2 > 10);
  CHECK(de < 2 * de0 + 1e-12);
  /* the same run losing its input work is stopped, naming the energy balance */
  rc = flex_orbit_run(N_ORBIT, 0.005, 10.0, 1, &de, &warnings, &err);
  CHECK(rc == FMB_ERR_NUMERIC);
  CHECK(!strcmp(err.where, "energy"));
}

/* the tidal work matters there: without the field's power booked the balance is off by far
 * more than the monitor's limit (the field's share of the energy) */
static void test_tidal_work_is_large(void) {
  fmb_model *m = tm_load("models/post_impact_flex.yaml");
  if (!m)
    return;
  fmb_data *d = orbit_data(m, N_ORBIT, FMB_ASSEMBLY_ARTICULATED);
  double *s = fmb_data_state(d);
  s[0] = 1000;
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  fmb_error err;
  for (int k = 1; k <= 2000; k++)
    fmb_step(m, d, st, 0.005, &err);
  fmb_outputs o;
  fmb_outputs_eval(m, d, &o, &err);
  printf("tidal work over 10 s from 1 km: %.6g J, kinetic energy %.6g J\n", o.work_input,
         o.energy_kinetic);
  CHECK(o.work_input > 1.0);
  CHECK_NEAR(o.energy_kinetic + o.energy_elastic, o.work_input, 1e-9 * o.work_input);
  fmb_stepper_free(st);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* ---------------------------------------------------------------------------------------
 * (5) a flexible body's tidal force, node by node
 * ------------------------------------------------------------------------------------- */

static void test_flexible_node_sum(void) {
  fmb_model *m = tm_load("models/post_impact_flex.yaml");
  char path[1024];
  snprintf(path, sizeof path, "%s/models/wings/robot_wing.fmbmodal.yaml", FLEXMB_SOURCE_DIR);
  fmb_modal_load_options mo;
  fmb_modal_load_options_default(&mo);
  fmb_error err;
  fmb_modal *md = fmb_modal_load(path, &mo, &err);
  CHECK(m && md);
  if (!m || !md)
    return;
  int b = fmb_model_find_body(m, "B2"), s = fmb_model_body_nmodes(m, b);
  int nn = fmb_model_body_nnodes(m, b), nm = md->n_modes;
  CHECK(nn == md->n_nodes && s <= nm);
  const double *pos = fmb_model_body_node_pos(m, b), *phi = fmb_model_body_node_phi(m, b);
  /* the compiled body's nodes are the file's (its shapes the file's first s modes) */
  double dpos = 0, dphi = 0;
  for (int k = 0; k < nn; k++)
    for (int r = 0; r < 3; r++) {
      dpos = fmax(dpos, fabs(pos[3 * k + r] - md->node_pos[3 * k + r]));
      for (int i = 0; i < s; i++)
        dphi = fmax(dphi, fabs(phi[(3 * k + r) * s + i] - md->phi[(3 * k + r) * nm + i]));
    }
  CHECK(dpos == 0 && dphi == 0);
  fmb_data *d = orbit_data(m, N_ORBIT, FMB_ASSEMBLY_ARTICULATED);
  double *st = fmb_data_state(d);
  int nq = fmb_model_nq(m);
  tm_rng = 7;
  for (int i = 0; i < fmb_model_ny(m); i++) {
    int q = fmb_model_coord_qidx(m, i);
    if (q >= 0)
      st[q] = 0.3 * tm_rand();
    st[nq + i] = 0.05 * tm_rand();
  }
  st[0] = 60, st[1] = -35, st[2] = 20;
  int qa = fmb_model_hinge_qoff(m, b) + fmb_model_hinge_nqpos(m, b) - s; /* a_j: y_j ends */
  for (int i = 0; i < s; i++)
    st[qa + i] = 0.2 * tm_rand(); /* a visible deformation */
  fmb_outputs o;
  CHECK(fmb_outputs_eval(m, d, &o, &err) == FMB_OK);
  double t = 1234.5, n2 = N_ORBIT * N_ORBIT, R[3] = {cos(N_ORBIT * t), sin(N_ORBIT * t), 0};
  double f[64], ref[64] = {0};
  CHECK(6 + s <= 64);
  fmbi_orbit_body_force(m, d, b, R, f);
  double r[3], A[9];
  fmb_data_body_pose(d, b, r, A);
  for (int k = 0; k < nn; k++) {
    double sk[3], p[3], g[3], Aphi[3];
    for (int c = 0; c < 3; c++) {
      sk[c] = pos[3 * k + c];
      for (int i = 0; i < s; i++)
        sk[c] += phi[(3 * k + c) * s + i] * st[qa + i];
    }
    mulv(p, A, sk); /* A s_k */
    double x[3] = {r[0] + p[0], r[1] + p[1], r[2] + p[2]}, xr = 3 * (R[0] * x[0] + R[1] * x[1]);
    for (int c = 0; c < 3; c++)
      g[c] = md->node_mass[k] * n2 * (xr * R[c] - x[c]);
    double tq[3];
    cross(tq, p, g);
    for (int c = 0; c < 3; c++)
      ref[c] += g[c], ref[3 + c] += tq[c];
    for (int i = 0; i < s; i++) {
      double ph[3] = {phi[3 * k * s + i], phi[(3 * k + 1) * s + i], phi[(3 * k + 2) * s + i]};
      mulv(Aphi, A, ph);
      ref[6 + i] += Aphi[0] * g[0] + Aphi[1] * g[1] + Aphi[2] * g[2];
    }
  }
  double e = 0, scale = 0;
  for (int r2 = 0; r2 < 6 + s; r2++)
    e = fmax(e, fabs(f[r2] - ref[r2])), scale = fmax(scale, fabs(ref[r2]));
  double emod = 0, smod = 0;
  for (int i = 0; i < s; i++)
    emod = fmax(emod, fabs(f[6 + i] - ref[6 + i])), smod = fmax(smod, fabs(ref[6 + i]));
  printf("wing B2 (%d nodes, %d modes): tidal force against the node sum, %.3g relative (modal "
         "forces %.3g relative, largest %.3g N)\n",
         nn, s, e / scale, emod / smod, smod);
  CHECK(e <= 1e-12 * scale);
  CHECK(emod <= 1e-10 * smod);
  fmb_modal_free(md);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* the three computational paths give one motion under the field */
static void test_paths_agree(void) {
  fmb_model *m = tm_load("models/post_impact_flex.yaml");
  if (!m)
    return;
  const fmb_assembly_kind paths[3] = {FMB_ASSEMBLY_ARTICULATED, FMB_ASSEMBLY_COMPOSITE,
                                      FMB_ASSEMBLY_JOURDAIN};
  int ns = fmb_model_nstate(m), ny = fmb_model_ny(m), nq = fmb_model_nq(m);
  double *x = calloc((size_t)ns, sizeof *x), *dx[3];
  tm_rng = 11;
  for (int i = 0; i < nq + ny; i++)
    x[i] = 0.3 * tm_rand();
  x[0] = 300, x[1] = -200, x[2] = 50;
  fmb_error err;
  for (int p = 0; p < 3; p++) {
    fmb_data *d = orbit_data(m, N_ORBIT, paths[p]);
    dx[p] = calloc((size_t)ns, sizeof *dx[p]);
    CHECK(fmb_forward(m, d, 777.0, x, dx[p], &err) == FMB_OK);
    fmb_data_free(d);
  }
  /* and without the field they differ from these: the field is seen */
  fmb_data *d0 = orbit_data(m, 0, FMB_ASSEMBLY_ARTICULATED);
  double *dz = calloc((size_t)ns, sizeof *dz), e = 0, sc = 0, ef = 0;
  fmb_forward(m, d0, 777.0, x, dz, &err);
  for (int i = nq; i < ns; i++) {
    sc = fmax(sc, fabs(dx[0][i]));
    e = fmax(e, fmax(fabs(dx[1][i] - dx[0][i]), fabs(dx[2][i] - dx[0][i])));
    ef = fmax(ef, fabs(dz[i] - dx[0][i]));
  }
  printf("paths under the field: largest difference %.3g of %.3g; the field's effect %.3g\n", e, sc,
         ef);
  CHECK(e <= 1e-10 * sc);
  CHECK(ef > 1e-6 * sc);
  fmb_data_free(d0);
  free(dz);
  for (int p = 0; p < 3; p++)
    free(dx[p]);
  free(x);
  fmb_model_free(m);
}

/* A scenario's environment: orbit: lands in its options; its run books the tidal work and does
 * not judge momentum; the lvlh_ columns follow the frame (at t = 0 LVLH is B0). */
static void test_scenario_run(void) {
  FILE *fp = fopen("orbit_run.yaml", "w");
  CHECK(fp != NULL);
  if (!fp)
    return;
  fprintf(fp, "format: flexmb-scenario\nversion: 1\nmodel: orbit_body.yaml\nt_final: 600\n"
              "dt: 0.5\nintegrator: rk4\nenvironment:\n  orbit:\n    mean_motion: 0.0011\n"
              "initial: {x1: 30, y1: 10, omega1_z: 0.002}\n"
              "columns: [t, x1, lvlh_base_x, lvlh_base_y, lvlh_base_gamma, work_input]\n");
  fclose(fp);
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load("orbit_run.yaml", &err);
  if (!sc) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  CHECK(sc != NULL);
  if (!sc)
    return;
  CHECK(sc->options.orbit_mean_motion == N_ORBIT);
  fmb_run_report rep;
  CHECK(fmb_run_scenario(sc, NULL, "orbit_run.csv", &rep, &err) == FMB_OK);
  CHECK(rep.completed);
  CHECK(!rep.health.momentum_checked);
  CHECK(rep.health.warnings == 0);
  CHECK(rep.energy_drift < 1e-12);
  CHECK(rep.momentum_drift > 1e-3); /* the field changes the momentum: it is no conserved one */
  printf("scenario run in orbit: energy drift %.3g, momentum drift %.3g (not judged)\n",
         rep.energy_drift, rep.momentum_drift);
  fmb_scenario_free(sc);
}

/* The target's lvlh_ columns: the child of the second free hinge on B0, its position turned
 * by -n t about the orbit normal, and a yaw about it less n t. */
static void test_lvlh_target(void) {
  fmb_model *m = tm_load("models/capture_scene.yaml");
  if (!m)
    return;
  fmb_data *d = orbit_data(m, N_ORBIT, FMB_ASSEMBLY_ARTICULATED);
  double *s = fmb_data_state(d), t = 700, nt = N_ORBIT * t, v[4];
  int ix = fmb_model_find_coord(m, "xt"), iy = fmb_model_find_coord(m, "yt");
  int ig = fmb_model_find_coord(m, "gammat");
  CHECK(ix >= 0 && iy >= 0 && ig >= 0);
  s[fmb_model_coord_qidx(m, ix)] = 12, s[fmb_model_coord_qidx(m, iy)] = -4;
  s[fmb_model_coord_qidx(m, ig)] = 0.7;
  fmb_data_set_time(d, t);
  fmb_error err;
  const char *names[4] = {"lvlh_target_x", "lvlh_target_y", "lvlh_target_gamma", "lvlh_base_x"};
  for (int k = 0; k < 4; k++)
    CHECK(fmb_column_value(m, d, names[k], &v[k], &err) == FMB_OK);
  double r[3], A[9];
  fmb_data_body_pose(d, fmb_model_find_body(m, "B10p"), r, A);
  CHECK_NEAR(v[0], cos(nt) * r[0] + sin(nt) * r[1], 1e-12);
  CHECK_NEAR(v[1], -sin(nt) * r[0] + cos(nt) * r[1], 1e-12);
  CHECK_NEAR(v[2], 0.7 - nt, 1e-12);
  fmb_data_body_pose(d, 0, r, A);
  CHECK_NEAR(v[3], cos(nt) * r[0] + sin(nt) * r[1], 1e-12);
  fmb_data_free(d);
  fmb_model_free(m);
}

int main(void) {
  RUN_CASE(test_rigid_vs_independent(FMB_ASSEMBLY_ARTICULATED));
  RUN_CASE(test_rigid_vs_independent(FMB_ASSEMBLY_JOURDAIN));
  RUN_CASE(test_clohessy_wiltshire());
  RUN_CASE(test_pitch_libration());
  RUN_CASE(test_flexible_node_sum());
  RUN_CASE(test_paths_agree());
  RUN_CASE(test_tidal_work_is_large());
  RUN_CASE(test_flexible_energy_balance());
  RUN_CASE(test_scenario_run());
  RUN_CASE(test_lvlh_target());
  TEST_MAIN_END();
}
