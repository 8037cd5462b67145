/* Reaction wheels (src/engine/actuators.c, fmb_model_spec_add_wheel): a free-floating base with
 * rotor bodies on revolute hinges, their motor torques from held commands.
 *   - momentum exchange: one wheel on z through the base's centroid, a constant torque u from
 *     rest: h = u t, the base's rate -u t / J_z, its angular momentum J_z omega + h = 0 to
 *     1e-12 of h; the wheel's speed u t (1/J + 1/J_z); the work-energy balance kept;
 *     a skewed wheel off the centroid on a spinning base keeps the total angular momentum;
 *   - torque saturation: a command beyond torque_max acts as torque_max (the rate's closed
 *     form) and is reported; speed saturation: the wheel's speed stops at speed_max at the
 *     closed form's time t_s = w_max / (u (1/J + 1/J_z)), to one step;
 *   - spin-down under viscous and Coulomb friction against
 *     w(t) = (w0 + T_c/c) exp(-c t / J_eff) - T_c/c, J_eff = 1 / (1/J + 1/J_z), and the energy
 *     lost booked as damping work;
 *   - a pyramid of 4 wheels: the body torque realised, -sum dh_i/dt a_i, equals the command to
 *     1e-12, on every computational path; the null space moves the wheels' speeds toward a
 *     target (w_i(t) = target (1 - exp(-k t / J))) while the base stays at rest. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "testutil.h"

#define JZ 150.0
#define JW 0.2 /* axial inertia of the wheels: a large servicer's (docs/gnc.md) */

/* A 500 kg base with inertia diag(100, 120, JZ) on a free hinge, its centroid at its origin. */
static fmb_model_spec *base_spec(void) {
  int parent[1] = {0};
  fmb_hinge_type type[1] = {FMB_HINGE_FREE};
  fmb_model_spec *sp = fmb_model_spec_tree(1, parent, type, "(wheel test)");
  sp->bodies[0].mass = 500;
  sp->bodies[0].inertia[0] = 100, sp->bodies[0].inertia[4] = 120, sp->bodies[0].inertia[8] = JZ;
  snprintf(sp->bodies[0].name, sizeof sp->bodies[0].name, "base");
  snprintf(sp->hinges[0].child, sizeof sp->hinges[0].child, "base");
  return sp;
}

static fmb_actuator_spec wheel(const char *name, const double pos[3], const double axis[3]) {
  fmb_actuator_spec w = {.inertia = JW, .mass = 5, .coulomb_band = 0.1};
  snprintf(w.name, sizeof w.name, "%s", name);
  snprintf(w.body, sizeof w.body, "base");
  memcpy(w.pos, pos, sizeof w.pos);
  memcpy(w.axis, axis, sizeof w.axis);
  return w;
}

static fmb_model *compile(fmb_model_spec *sp) {
  fmb_error err;
  fmb_model *m = fmb_model_compile(sp, &err);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "compile: %s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  fmb_model_spec_free(sp);
  CHECK(m != NULL);
  return m;
}

/* One wheel on z at the centroid with the given limits and friction. */
static fmb_model *one_wheel(double torque_max, double speed_max, double viscous, double coulomb) {
  fmb_model_spec *sp = base_spec();
  double o[3] = {0, 0, 0}, z[3] = {0, 0, 2}; /* the axis is normalized */
  fmb_actuator_spec w = wheel("rw1", o, z);
  w.torque_max = torque_max, w.speed_max = speed_max, w.viscous = viscous, w.coulomb = coulomb;
  CHECK(fmb_model_spec_add_wheel(sp, &w, NULL) == FMB_OK);
  return compile(sp);
}

static double balance(const fmb_model *m, fmb_data *d) {
  fmb_outputs o;
  fmb_outputs_eval(m, d, &o, NULL);
  return o.energy_kinetic + o.energy_elastic - o.work_input + o.work_damping;
}

static void run(const fmb_model *m, fmb_data *d, double h, long n) {
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  fmb_error err;
  for (long k = 0; k < n; k++)
    if (fmb_step(m, d, s, h, &err) != FMB_OK) {
      CHECK(0);
      break;
    }
  fmb_stepper_free(s);
}

static void test_momentum_exchange(void) {
  fmb_model *m = one_wheel(0, 0, 0, 0);
  if (!m)
    return;
  CHECK(fmb_model_nact(m) == 1 && fmb_model_find_actuator(m, "rw1") == 0);
  CHECK(fmb_model_find_actuator(m, "rw2") == -1);
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  int nq = fmb_model_nq(m), iw = fmb_model_find_coord(m, "rw1");
  int iwz = 5; /* the base's rate about z (c1_5, Euler at 0) */
  double u = 0.1, h = 0.01, e0 = balance(m, d);
  fmb_data_act(d)[0] = u;
  run(m, d, h, 10000); /* 100 s */
  double t = fmb_data_time(d), *s = fmb_data_state(d);
  fmb_outputs o;
  fmb_outputs_eval(m, d, &o, NULL);
  double hw = fmb_data_wheel_momentum(m, d, 0), wz = s[nq + iwz];
  CHECK_NEAR(hw, u * t, 1e-12 * u * t);
  CHECK_NEAR(wz, -u * t / JZ, 1e-12 * u * t / JZ);
  CHECK_NEAR(JZ * wz + hw, 0, 1e-12 * u * t); /* the base's and the wheel's */
  CHECK_NEAR(o.angmom[2], 0, 1e-12 * u * t);  /* the model's total */
  CHECK_NEAR(fmb_data_wheel_speed(m, d, 0), s[nq + iw], 0);
  CHECK_NEAR(s[nq + iw], u * t * (1 / JW + 1 / JZ), 1e-12 * u * t / JW);
  CHECK_NEAR(fmb_data_act_applied(d, 0), u, 0);
  CHECK(fmb_data_act_saturation(d, 0) == 0);
  CHECK_NEAR(o.work_input, 0.5 * hw * hw * (1 / JW + 1 / JZ), 1e-10 * o.work_input);
  CHECK_NEAR(balance(m, d), e0, 1e-12 * o.work_input);
  fmb_data_free(d);
  fmb_model_free(m);

  /* a skewed wheel off the centroid, the base spinning: L kept (Gill's error, dt^4) */
  fmb_model_spec *sp = base_spec();
  double p[3] = {0.3, -0.2, 0.1}, a[3] = {1, 1, 1};
  fmb_actuator_spec w = wheel("rw1", p, a);
  CHECK(fmb_model_spec_add_wheel(sp, &w, NULL) == FMB_OK);
  if (!(m = compile(sp)))
    return;
  d = fmb_data_create(m, NULL, NULL);
  s = fmb_data_state(d);
  nq = fmb_model_nq(m);
  s[nq + 3] = 0.01, s[nq + 4] = -0.02, s[nq + 5] = 0.015;
  s[nq + fmb_model_find_coord(m, "rw1")] = 50;
  fmb_outputs o0;
  fmb_outputs_eval(m, d, &o0, NULL);
  e0 = balance(m, d);
  fmb_data_act(d)[0] = 0.2;
  run(m, d, 0.005, 20000);
  fmb_outputs_eval(m, d, &o, NULL);
  for (int k = 0; k < 3; k++)
    CHECK_NEAR(o.angmom[k], o0.angmom[k], 1e-11 * o.angmom_scale);
  CHECK_NEAR(balance(m, d), e0, 1e-10 * fabs(o.work_input));
  CHECK(fabs(o.work_input) > 100);
  fmb_data_free(d);
  fmb_model_free(m);
}

static void test_saturation(void) {
  /* torque: a command of 0.5 N m on a 0.2 N m wheel */
  fmb_model *m = one_wheel(0.2, 0, 0, 0);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  int nq = fmb_model_nq(m), iwz = 5; /* the base's rate about z (c1_5, Euler at 0) */
  fmb_data_act(d)[0] = 0.5;
  run(m, d, 0.01, 1000);
  double t = fmb_data_time(d);
  CHECK_NEAR(fmb_data_state(d)[nq + iwz], -0.2 * t / JZ, 1e-12 * 0.2 * t / JZ);
  CHECK_NEAR(fmb_data_act_applied(d, 0), 0.2, 0);
  CHECK(fmb_data_act_saturation(d, 0) == FMB_ACT_SAT_TORQUE);
  fmb_data_act(d)[0] = -0.7;
  run(m, d, 0.01, 1);
  CHECK_NEAR(fmb_data_act_applied(d, 0), -0.2, 0);
  fmb_data_free(d);
  fmb_model_free(m);

  /* speed: 0.1 N m toward 60 rad/s; full torque until w1 = (1 - band) w_max, reached at
   * t1 = w1 / (u k), k = 1/J + 1/J_z; then dw/dt = u k (w_max - w) / delta (delta = band w_max),
   * w = w_max - delta exp(-u k (t - t1) / delta): never beyond w_max */
  double u = 0.1, wmax = 60, h = 0.01, kk = 1 / JW + 1 / JZ, delta = FMB_ACT_SPEED_BAND * wmax;
  double t1 = (wmax - delta) / (u * kk);
  if (!(m = one_wheel(0, wmax, 0, 0)))
    return;
  d = fmb_data_create(m, NULL, NULL);
  fmb_data_act(d)[0] = u;
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  double t_first = -1, wpeak = 0, w_at = 0, t_at = ceil((t1 + 3) / h) * h;
  for (long k = 1; k <= 20000; k++) {
    CHECK(fmb_step(m, d, s, h, NULL) == FMB_OK);
    double w = fmb_data_wheel_speed(m, d, 0);
    wpeak = fmax(wpeak, w);
    if (t_first < 0 && (fmb_data_act_saturation(d, 0) & FMB_ACT_SAT_SPEED))
      t_first = fmb_data_time(d);
    if (fabs(fmb_data_time(d) - t_at) < 0.5 * h)
      w_at = w;
  }
  CHECK(t_first >= t1 && t_first <= t1 + 2 * h); /* the step after the one that crosses w1 */
  CHECK(wpeak < wmax);
  CHECK_NEAR(w_at, wmax - delta * exp(-u * kk * (t_at - t1) / delta), 1e-6);
  CHECK_NEAR(wpeak, wmax, 1e-12 * wmax);
  fmb_stepper_free(s);
  fmb_data_free(d);
  fmb_model_free(m);
}

static void test_spin_down(void) {
  double c = 1e-3, tc = 2e-3, w0 = 100, jeff = 1 / (1 / JW + 1 / JZ);
  fmb_model *m = one_wheel(0, 0, c, tc);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  int nq = fmb_model_nq(m), iw = fmb_model_find_coord(m, "rw1");
  fmb_data_state(d)[nq + iw] = w0;
  double e0 = balance(m, d);
  run(m, d, 0.01, 6000);
  double t = fmb_data_time(d), w = fmb_data_wheel_speed(m, d, 0);
  double ref = (w0 + tc / c) * exp(-c * t / jeff) - tc / c;
  CHECK_NEAR(w, ref, 1e-10 * w0);
  CHECK(w < 0.8 * w0);
  CHECK_NEAR(fmb_data_act_friction(d, 0), c * w + tc, 1e-12);
  fmb_outputs o;
  fmb_outputs_eval(m, d, &o, NULL);
  CHECK(o.work_input == 0);
  CHECK(o.work_damping > 0.4 * e0);
  CHECK_NEAR(balance(m, d), e0, 1e-12 * e0);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* The pyramid: 4 wheels at 54.74 deg from z (cos = 1/sqrt 3), 90 deg apart about it. */
static fmb_model *pyramid(void) {
  fmb_model_spec *sp = base_spec();
  double s = sqrt(2.0 / 3.0), c = sqrt(1.0 / 3.0);
  double ax[4][3] = {{s, 0, c}, {0, s, c}, {-s, 0, c}, {0, -s, c}};
  for (int i = 0; i < 4; i++) {
    char name[8];
    snprintf(name, sizeof name, "rw%d", i + 1);
    double p[3] = {0.5 * ax[i][0], 0.5 * ax[i][1], 0.2};
    fmb_actuator_spec w = wheel(name, p, ax[i]);
    CHECK(fmb_model_spec_add_wheel(sp, &w, NULL) == FMB_OK);
  }
  return compile(sp);
}

/* -sum_i dh_i/dt a_i at rest (the base's attitude the identity): dh_i/dt = J (a_i . domega +
 * d2w_i), from the accelerations of an evaluation */
static void realised(const fmb_model *m, fmb_data *d, double T[3]) {
  int nq = fmb_model_nq(m), ny = fmb_model_ny(m);
  double ds[64];
  CHECK(fmb_forward(m, d, 0, fmb_data_state(d), ds, NULL) == FMB_OK);
  const double *ydd = ds + nq;
  T[0] = T[1] = T[2] = 0;
  (void)ny;
  for (int k = 0; k < fmb_model_nact(m); k++) {
    double a[3];
    fmb_model_actuator_axis(m, k, a);
    int iy = fmb_model_hinge_yoff(m, fmb_model_actuator_hinge(m, k));
    double hd = JW * (a[0] * ydd[3] + a[1] * ydd[4] + a[2] * ydd[5] + ydd[iy]);
    for (int r = 0; r < 3; r++)
      T[r] -= hd * a[r];
  }
}

static void test_array(void) {
  fmb_model *m = pyramid();
  if (!m)
    return;
  double T[3] = {0.05, -0.03, 0.08}, R[3];
  fmb_assembly_kind asm_[3] = {FMB_ASSEMBLY_ARTICULATED, FMB_ASSEMBLY_JOURDAIN,
                               FMB_ASSEMBLY_COMPOSITE};
  for (int p = 0; p < 3; p++) {
    fmb_options opt;
    fmb_options_default(&opt);
    opt.assembly = asm_[p];
    fmb_data *d = fmb_data_create(m, &opt, NULL);
    CHECK(fmb_wheels_command(m, d, 0, T, 0, NULL, NULL) == FMB_OK);
    realised(m, d, R);
    for (int r = 0; r < 3; r++)
      CHECK_NEAR(R[r], T[r], 1e-12 * 0.1);
    /* the minimum-norm distribution: u = -A+ T has no null-space part, sum u_i n_i = 0 */
    double *u = fmb_data_act(d);
    CHECK_NEAR(u[0] - u[1] + u[2] - u[3], 0, 1e-15);
    fmb_data_free(d);
  }

  /* the null space: speeds toward +-10 rad/s, no body torque */
  double zero[3] = {0, 0, 0}, target[4] = {10, -10, 10, -10}, k = 0.02;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  CHECK(fmb_wheels_command(m, d, 0, zero, k, target, NULL) == FMB_OK);
  realised(m, d, R);
  double un = fabs(fmb_data_act(d)[0]);
  CHECK(un > 0.1);
  for (int r = 0; r < 3; r++)
    CHECK_NEAR(R[r], 0, 1e-12 * un);
  fmb_stepper *s = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  int nq = fmb_model_nq(m);
  for (long n = 0; n < 2000; n++) { /* the controller at every step of 0.01 s, 20 s */
    CHECK(fmb_wheels_command(m, d, 0, zero, k, target, NULL) == FMB_OK);
    CHECK(fmb_step(m, d, s, 0.01, NULL) == FMB_OK);
  }
  double t = fmb_data_time(d);
  /* a discrete law held for h: w_n = target (1 - (1 - k h / J)^n), near the continuous one */
  double decay = pow(1 - k * 0.01 / JW, 2000);
  for (int i = 0; i < 4; i++) {
    CHECK_NEAR(fmb_data_wheel_speed(m, d, i), target[i] * (1 - decay), 1e-12 * 10);
    CHECK_NEAR(fmb_data_wheel_speed(m, d, i), target[i] * (1 - exp(-k * t / JW)), 2e-3);
  }
  CHECK(fabs(fmb_data_wheel_speed(m, d, 0)) > 8);
  for (int r = 3; r < 6; r++)
    CHECK_NEAR(fmb_data_state(d)[nq + r], 0, 1e-14);
  fmb_stepper_free(s);

  /* fewer than 3 wheels, or a plane of axes, is refused */
  fmb_error err;
  CHECK(fmb_wheels_command(m, d, 1, zero, 0, NULL, &err) == FMB_ERR_INPUT);
  fmb_data_free(d);
  fmb_model_free(m);
}

static void test_refusals(void) {
  fmb_model_spec *sp = base_spec();
  double o[3] = {0, 0, 0}, z[3] = {0, 0, 1}, zero[3] = {0, 0, 0};
  fmb_actuator_spec w = wheel("rw1", o, zero);
  fmb_error err;
  CHECK(fmb_model_spec_add_wheel(sp, &w, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "axis") != NULL);
  w = wheel("rw1", o, z);
  w.torque_max = -1;
  CHECK(fmb_model_spec_add_wheel(sp, &w, &err) == FMB_OK);
  CHECK(fmb_model_compile(sp, &err) == NULL);
  CHECK(strstr(err.msg, "torque_max") != NULL);
  sp->actuators[0].torque_max = 0;
  snprintf(sp->actuators[0].hinge, FMB_NAME_MAX, "nohinge");
  CHECK(fmb_model_compile(sp, &err) == NULL);
  CHECK(strstr(err.msg, "nohinge") != NULL);
  snprintf(sp->actuators[0].hinge, FMB_NAME_MAX, "rw1");
  sp->bodies[1].inertia[0] += 0.01; /* no longer symmetric about its axis */
  CHECK(fmb_model_compile(sp, &err) == NULL);
  CHECK(strstr(err.msg, "symmetric") != NULL);
  sp->bodies[1].inertia[0] -= 0.01;
  fmb_model *m = fmb_model_compile(sp, &err);
  CHECK(m != NULL);
  fmb_model_spec_free(sp);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  fmb_data_act(d)[0] = NAN;
  double ds[64];
  CHECK(fmb_forward(m, d, 0, fmb_data_state(d), ds, &err) == FMB_ERR_NUMERIC);
  CHECK(strstr(err.msg, "rw1") != NULL);
  fmb_data_free(d);
  fmb_model_free(m);
}

/* A two-link arm on B0 (H1 about z at the origin, H2 about z at the end of link 1), a motor on
 * joint `motor` (1 or 2) with gear N and rotor inertia jr; or, motor 0, the rotor a body
 * welded to link 1 at H1 with the axial inertia jn (the rotor turning with the joint, N = 1). */
static fmb_model *arm(int motor, double gear, double jr, double jn) {
  int parent[3] = {0, 1, 1};
  fmb_hinge_type type[3] = {FMB_HINGE_REVOLUTE, FMB_HINGE_REVOLUTE, FMB_HINGE_FIXED};
  fmb_model_spec *sp = fmb_model_spec_tree(motor ? 2 : 3, parent, type, "(motor test)");
  for (int i = 0; i < 2; i++) {
    fmb_body_spec *b = &sp->bodies[i];
    b->mass = 10 - 4 * i, b->com[0] = 0.5;
    b->inertia[0] = 0.1, b->inertia[4] = 0.9 - 0.3 * i, b->inertia[8] = 0.9 - 0.2 * i;
  }
  sp->hinges[1].p[0] = 1.0;
  if (!motor) { /* the rotor: a disc about z at link 1's origin, massless (welded) */
    sp->bodies[2].inertia[0] = sp->bodies[2].inertia[4] = 0.5 * jn, sp->bodies[2].inertia[8] = jn;
  } else {
    sp->n_actuators = 1;
    sp->actuators = calloc(1, sizeof *sp->actuators);
    fmb_actuator_spec *a = sp->actuators;
    snprintf(a->name, sizeof a->name, "m%d", motor);
    snprintf(a->hinge, sizeof a->hinge, "H%d", motor);
    a->type = FMB_ACTUATOR_MOTOR, a->gear = gear, a->rotor_inertia = jr, a->torque_max = 40;
  }
  return compile(sp);
}

static void accel(const fmb_model *m, fmb_assembly_kind as, const double *q, double *ydd) {
  fmb_options o;
  fmb_options_default(&o);
  o.assembly = as;
  fmb_data *d = fmb_data_create(m, &o, NULL);
  double *s = fmb_data_state(d), ds[16];
  int ny = fmb_model_ny(m);
  for (int i = 0; i < 2 * ny; i++)
    s[i] = q[i];
  fmb_data_ctrl(d)[0] = 3, fmb_data_ctrl(d)[1] = -2;
  if (fmb_model_nact(m) > 0)
    fmb_data_act(d)[0] = 50; /* beyond torque_max: 40 */
  CHECK(fmb_forward(m, d, 0, s, ds, NULL) == FMB_OK);
  for (int i = 0; i < ny; i++)
    ydd[i] = ds[ny + i];
  fmb_data_free(d);
}

static void test_motor(void) {
  double q[4] = {0.3, -0.7, 0.4, 1.1}, jn = 0.05, a[2], b[2], c[2];
  /* on joint 1 (B0 its carrier): N = 1 and N = 10 with J_r = jn / N^2, against the rotor as a
   * body welded to link 1; the rotor's torque 40 N m added to joint 1's 3 N m */
  fmb_model *mb = arm(0, 1, 0, jn);
  if (!mb)
    return;
  fmb_model *mb_ctrl = mb;
  double qb[4] = {q[0], q[1], q[2], q[3]};
  fmb_data *d = fmb_data_create(mb_ctrl, NULL, NULL);
  double *s = fmb_data_state(d), ds[16];
  for (int i = 0; i < 4; i++)
    s[i] = qb[i];
  fmb_data_ctrl(d)[0] = 3 + 40, fmb_data_ctrl(d)[1] = -2;
  CHECK(fmb_forward(mb, d, 0, s, ds, NULL) == FMB_OK);
  b[0] = ds[2], b[1] = ds[3];
  fmb_data_free(d);
  double gears[2] = {1, 10};
  for (int g = 0; g < 2; g++) {
    fmb_model *ma = arm(1, gears[g], jn / (gears[g] * gears[g]), 0);
    if (!ma)
      continue;
    fmb_assembly_kind as[3] = {FMB_ASSEMBLY_ARTICULATED, FMB_ASSEMBLY_JOURDAIN,
                               FMB_ASSEMBLY_COMPOSITE};
    for (int p = 0; p < 3; p++) {
      accel(ma, as[p], q, a);
      for (int i = 0; i < 2; i++)
        CHECK_NEAR(a[i], b[i], 1e-12 * fabs(b[i]));
    }
    fmb_model_free(ma);
  }
  fmb_model_free(mb);
  /* without the armature the accelerations differ (the test sees the rotor) */
  fmb_model *m0 = arm(1, 1, 0, 0);
  if (m0) {
    accel(m0, FMB_ASSEMBLY_ARTICULATED, q, c);
    CHECK(fabs(c[0] - b[0]) > 1e-3 * fabs(b[0]));
    fmb_model_free(m0);
  }
  /* on joint 2 (link 1 its moving carrier): every path agrees; the work-energy balance with
   * the rotor's 1/2 N^2 J_r q̇^2 in the kinetic energy */
  fmb_model *m2 = arm(2, 50, 2e-5, 0);
  if (!m2)
    return;
  double r[2];
  accel(m2, FMB_ASSEMBLY_JOURDAIN, q, r);
  accel(m2, FMB_ASSEMBLY_ARTICULATED, q, a);
  accel(m2, FMB_ASSEMBLY_COMPOSITE, q, c);
  for (int i = 0; i < 2; i++) {
    CHECK_NEAR(a[i], r[i], 1e-12 * fabs(r[i]));
    CHECK_NEAR(c[i], r[i], 1e-12 * fabs(r[i]));
  }
  d = fmb_data_create(m2, NULL, NULL);
  s = fmb_data_state(d);
  for (int i = 0; i < 4; i++)
    s[i] = q[i];
  double e0 = balance(m2, d);
  fmb_data_act(d)[0] = 1.5;
  run(m2, d, 0.001, 2000);
  fmb_outputs o;
  fmb_outputs_eval(m2, d, &o, NULL);
  CHECK(fabs(o.work_input) > 1);
  CHECK_NEAR(balance(m2, d), e0, 1e-9 * fabs(o.work_input));
  CHECK_NEAR(fmb_data_act_applied(d, 0), 1.5, 0);
  fmb_data_free(d);
  fmb_model_free(m2);
}

/* Thrusters on the base (500 kg, J_z = 150): t1 along x through the centroid, t2 along x at
 * (0, 1, 0); 10 N, a PWM period of 1 s, a minimum impulse bit of 0.5 N s (0.05 s on). */
static fmb_model *thrusters(void) {
  fmb_model_spec *sp = base_spec();
  sp->n_actuators = 2;
  sp->actuators = calloc(2, sizeof *sp->actuators);
  for (int i = 0; i < 2; i++) {
    fmb_actuator_spec *a = &sp->actuators[i];
    snprintf(a->name, sizeof a->name, "t%d", i + 1);
    snprintf(a->body, sizeof a->body, "base");
    a->type = FMB_ACTUATOR_THRUSTER, a->axis[0] = 2, a->pos[1] = i;
    a->force = 10, a->pwm_period = 1, a->min_impulse = 0.5, a->isp = 220;
  }
  return compile(sp);
}

static void test_thruster(void) {
  fmb_model *m = thrusters();
  if (!m)
    return;
  CHECK(fmb_model_actuator_type(m, 0) == FMB_ACTUATOR_THRUSTER);
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  int nq = fmb_model_nq(m);
  /* duty 0.3 over one period: the impulse duty F T = 3 N s, all of it in the base's momentum */
  fmb_data_act(d)[0] = 0.3;
  run(m, d, 0.01, 100);
  fmb_outputs o;
  fmb_outputs_eval(m, d, &o, NULL);
  CHECK_NEAR(o.momentum[0], 0.3 * 10 * 1, 1e-12 * 3);
  CHECK_NEAR(fmb_data_state(d)[nq + 0], 3.0 / 500, 1e-12 * 3.0 / 500);
  CHECK_NEAR(fmb_data_act_applied(d, 0), 0, 0); /* off at t = 0.99 s */
  /* a pulse below the minimum impulse bit (0.04 s x 10 N < 0.5 N s) is not fired */
  fmb_data_act(d)[0] = 0.04;
  run(m, d, 0.01, 100);
  fmb_outputs_eval(m, d, &o, NULL);
  CHECK_NEAR(o.momentum[0], 3, 1e-12 * 3);
  CHECK(fmb_data_act_saturation(d, 0) == FMB_ACT_SAT_MIB);
  /* at 0.06 s it is: 0.6 N s more */
  fmb_data_act(d)[0] = 0.06;
  run(m, d, 0.01, 100);
  fmb_outputs_eval(m, d, &o, NULL);
  CHECK_NEAR(o.momentum[0], 3.6, 1e-12 * 3.6);
  /* duty 1.5 is clipped to 1 */
  fmb_data_act(d)[0] = 1.5;
  run(m, d, 0.01, 100);
  fmb_outputs_eval(m, d, &o, NULL);
  CHECK_NEAR(o.momentum[0], 13.6, 1e-12 * 13.6);
  CHECK(fmb_data_act_saturation(d, 0) == FMB_ACT_SAT_TORQUE);
  CHECK_NEAR(fmb_data_act_applied(d, 0), 10, 0);
  fmb_data_free(d);

  /* off the centroid, body-fixed: the torque -1 m x 10 N about z turns with the base, so its
   * rate after a pulse of 0.3 s is -3 / J_z exactly; the work-energy balance holds */
  d = fmb_data_create(m, NULL, NULL);
  double e0 = balance(m, d);
  fmb_data_act(d)[1] = 0.3;
  run(m, d, 0.01, 100);
  CHECK_NEAR(fmb_data_state(d)[nq + 5], -3.0 / JZ, 1e-12 * 3.0 / JZ);
  fmb_outputs_eval(m, d, &o, NULL);
  CHECK(o.work_input > 0);
  CHECK_NEAR(balance(m, d), e0, 1e-12 * o.work_input);
  fmb_data_free(d);
  fmb_model_free(m);
}

int main(void) {
  RUN_CASE(test_momentum_exchange());
  RUN_CASE(test_saturation());
  RUN_CASE(test_spin_down());
  RUN_CASE(test_array());
  RUN_CASE(test_refusals());
  RUN_CASE(test_motor());
  RUN_CASE(test_thruster());
  TEST_MAIN_END();
}
