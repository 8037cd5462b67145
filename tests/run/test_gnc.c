/* Sensors and sampled controllers (src/run/gnc.c): each sensor's noise against its
 * specification over 1e5 samples (white noise, the angle random walk's growth, the
 * Gauss-Markov bias, the quantization and the star tracker's attitude noise), the
 * zero-order hold and delay of a controller's command at the expected steps, bit-identical
 * reruns with one seed and different ones with another, and the built-in attitude PD
 * holding a free rigid body after a disturbance with the damping it was designed for. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexmb/compare.h"
#include "flexmb/files.h"
#include "flexmb/mission.h"
#include "flexmb/run.h"
#include "run/gnc.h"
#include "testutil.h"

#define NS 100000
static const double PI = 3.14159265358979323846;

static fmb_sensor_spec gyro_spec(double arw, double sb, double tau, double q) {
  fmb_sensor_spec s;
  memset(&s, 0, sizeof s);
  s.kind = FMB_SENSOR_GYRO;
  s.axes[0] = s.axes[4] = s.axes[8] = 1;
  s.arw = arw, s.bias_instability = sb, s.bias_time = tau, s.quantization = q;
  return s;
}

static double std_of(const double *x, long n) {
  double m = 0, v = 0;
  for (long i = 0; i < n; i++)
    m += x[i];
  m /= (double)n;
  for (long i = 0; i < n; i++)
    v += (x[i] - m) * (x[i] - m);
  return sqrt(v / (double)(n - 1));
}

/* The angle random walk: a sample's white noise of std arw/sqrt(T) on each axis, and its
 * integral over N samples growing as arw sqrt(N T) across independent gyros. */
static void test_gyro_arw(void) {
  const double arw = 1e-4, T = 0.01;
  fmb_sensor_spec sp = gyro_spec(arw, 0, 300, 0);
  fmbi_sensor_model s;
  fmbi_sensor_model_init(&s, &sp, T, 42, 0);
  double *x = malloc(sizeof(double) * 3 * NS), w0[3] = {0.1, -0.2, 0.3}, out[3];
  for (long i = 0; i < NS; i++) {
    fmbi_gyro_measure(&s, w0, out);
    for (int k = 0; k < 3; k++)
      x[k * NS + i] = out[k] - w0[k];
  }
  for (int k = 0; k < 3; k++) {
    double sd = std_of(x + k * NS, NS);
    printf("gyro axis %d: std %.6g, specified %.6g (ratio %.4f)\n", k, sd, arw / sqrt(T),
           sd / (arw / sqrt(T)));
    CHECK(fabs(sd / (arw / sqrt(T)) - 1) < 0.05);
  }
  /* 2000 gyros of their own streams, 500 samples (5 s): the angle's spread */
  const int M = 2000, N = 500;
  double *ang = malloc(sizeof(double) * M);
  for (int j = 0; j < M; j++) {
    fmbi_sensor_model_init(&s, &sp, T, 42, j);
    double a = 0;
    for (int i = 0; i < N; i++) {
      fmbi_gyro_measure(&s, w0, out);
      a += (out[2] - w0[2]) * T;
    }
    ang[j] = a;
  }
  double sd = std_of(ang, M), want = arw * sqrt(N * T);
  printf("angle after %g s: std %.6g rad, arw sqrt(t) = %.6g (ratio %.4f)\n", N * T, sd, want,
         sd / want);
  CHECK(fabs(sd / want - 1) < 0.05);
  free(ang);
  free(x);
}

/* The bias instability: a Gauss-Markov process of stationary std sigma_b and correlation
 * time tau, its lag-j autocorrelation exp(-j T / tau). */
static void test_gyro_bias(void) {
  const double sb = 2e-5, T = 0.1, tau = 1.0;
  fmb_sensor_spec sp = gyro_spec(0, sb, tau, 0);
  fmbi_sensor_model s;
  fmbi_sensor_model_init(&s, &sp, T, 3, 1);
  double *x = malloc(sizeof(double) * NS), w0[3] = {0, 0, 0}, out[3];
  for (long i = 0; i < NS; i++) {
    fmbi_gyro_measure(&s, w0, out);
    x[i] = out[0];
  }
  double sd = std_of(x, NS);
  printf("bias: std %.6g, specified %.6g (ratio %.4f)\n", sd, sb, sd / sb);
  CHECK(fabs(sd / sb - 1) < 0.05);
  for (int lag = 1; lag <= 10; lag *= 10) {
    double c = 0;
    for (long i = 0; i + lag < NS; i++)
      c += x[i] * x[i + lag];
    c /= (double)(NS - lag) * sd * sd;
    printf("bias: lag %d autocorrelation %.4f, exp(-lag T/tau) %.4f\n", lag, c,
           exp(-lag * T / tau));
    CHECK(fabs(c - exp(-lag * T / tau)) < 0.03);
  }
  free(x);
}

/* Quantization: every reading an exact multiple of the step, within half a step of the rate. */
static void test_quantization(void) {
  const double q = 1e-3;
  fmb_sensor_spec sp = gyro_spec(0, 0, 300, q);
  fmbi_sensor_model s;
  fmbi_sensor_model_init(&s, &sp, 0.01, 1, 0);
  int bad = 0;
  fmbi_rng r;
  fmbi_rng_seed(&r, 9, 0);
  for (long i = 0; i < NS; i++) {
    double w[3] = {fmbi_rng_gauss(&r), fmbi_rng_gauss(&r), fmbi_rng_gauss(&r)}, out[3];
    fmbi_gyro_measure(&s, w, out);
    for (int k = 0; k < 3; k++)
      bad += out[k] != q * nearbyint(out[k] / q) || fabs(out[k] - w[k]) > 0.5 * q * (1 + 1e-12);
  }
  CHECK(bad == 0);
  fmb_sensor_spec ep;
  memset(&ep, 0, sizeof ep);
  ep.kind = FMB_SENSOR_ENCODER, ep.resolution = 2 * 3.141592653589793 / 4096;
  fmbi_sensor_model e;
  fmbi_sensor_model_init(&e, &ep, 0.01, 1, 0);
  double out[2];
  fmbi_encoder_measure(&e, 0.3, 0.7, out);
  CHECK(out[0] == ep.resolution * 196 && out[1] == 0.7); /* 0.3 / res = 195.57 */
}

/* The star tracker: the rotation from the true attitude to the reading, per body axis, with
 * the specified standard deviations. */
static void test_star_tracker(void) {
  fmb_sensor_spec sp;
  memset(&sp, 0, sizeof sp);
  sp.kind = FMB_SENSOR_STAR_TRACKER;
  sp.noise[0] = 1e-5, sp.noise[1] = 2e-5, sp.noise[2] = 1e-4;
  fmbi_sensor_model s;
  fmbi_sensor_model_init(&s, &sp, 0.1, 5, 2);
  double q[4] = {cos(0.4), sin(0.4) * 0.6, 0, sin(0.4) * 0.8}, out[4];
  double *x = malloc(sizeof(double) * 3 * NS);
  for (long i = 0; i < NS; i++) {
    fmbi_star_tracker_measure(&s, q, out);
    /* dq = q^* (x) out, the small rotation 2 dq_xyz */
    double a[4] = {q[0], -q[1], -q[2], -q[3]};
    double d1 = a[0] * out[1] + a[1] * out[0] + a[2] * out[3] - a[3] * out[2];
    double d2 = a[0] * out[2] - a[1] * out[3] + a[2] * out[0] + a[3] * out[1];
    double d3 = a[0] * out[3] + a[1] * out[2] - a[2] * out[1] + a[3] * out[0];
    double d0 = a[0] * out[0] - a[1] * out[1] - a[2] * out[2] - a[3] * out[3];
    double sg = d0 < 0 ? -2 : 2;
    x[i] = sg * d1, x[NS + i] = sg * d2, x[2 * NS + i] = sg * d3;
  }
  for (int k = 0; k < 3; k++) {
    double sd = std_of(x + k * NS, NS);
    printf("star tracker axis %d: std %.6g rad, specified %.6g (ratio %.4f)\n", k, sd, sp.noise[k],
           sd / sp.noise[k]);
    CHECK(fabs(sd / sp.noise[k] - 1) < 0.05);
  }
  free(x);
}

/* The generator: the same (seed, stream) the same numbers, another stream others. */
static void test_streams(void) {
  fmbi_rng a, b, c;
  fmbi_rng_seed(&a, 7, 3);
  fmbi_rng_seed(&b, 7, 3);
  fmbi_rng_seed(&c, 7, 4);
  int same = 1, diff = 0;
  for (int i = 0; i < 1000; i++) {
    uint64_t x = fmbi_rng_next(&a), y = fmbi_rng_next(&b), z = fmbi_rng_next(&c);
    same &= x == y;
    diff += x != z;
  }
  CHECK(same && diff == 1000);
}

/* ---- through the run ---- */

static char dir[64];

static void write_file(const char *name, const char *text) {
  char path[256];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *fp = fopen(path, "w");
  CHECK(fp != NULL);
  if (fp) {
    fputs(text, fp);
    fclose(fp);
  }
}

static fmb_trace *run(const char *yaml, const char *csv, const fmb_run_options *ro, fmb_status want,
                      const char *msg) {
  char path[256], out[256];
  snprintf(path, sizeof path, "%s/%s", dir, yaml);
  snprintf(out, sizeof out, "%s/%s", dir, csv);
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load(path, &err);
  CHECK(sc != NULL);
  if (!sc) {
    fprintf(stderr, "%s\n", err.msg);
    return NULL;
  }
  fmb_run_report rep;
  fmb_status st = fmb_run_scenario(sc, ro, out, &rep, &err);
  fmb_scenario_free(sc);
  CHECK(st == want);
  if (st != want || st != FMB_OK) {
    if (st != FMB_OK)
      printf("  (%s)\n", err.msg);
    if (msg)
      CHECK(strstr(err.msg, msg) != NULL);
    return NULL;
  }
  fmb_trace *tr = fmb_trace_load(out, &err);
  CHECK(tr != NULL);
  return tr;
}

static const char *model_text = "format: flexmb-model\nversion: 1\nname: body\n"
                                "bodies:\n  - {name: base, mass: 500, inertia: [100, 200, 300]}\n"
                                "  - {name: link, mass: 1, inertia: [0.1, 0.1, 0.1], com: [0.5, "
                                "0, 0]}\n"
                                "hinges:\n  - {name: H0, type: free, parent: B0, child: base}\n"
                                "  - {name: J1, type: revolute, parent: base, child: link, p: [1, "
                                "0, 0], coord: theta1}\n";

static int ctrl_calls;
static int step_controller(const fmb_sensor_readings *in, double *ctrl, double *wrench, void *user,
                           fmb_error *err) {
  (void)wrench, (void)user, (void)err;
  ctrl_calls++;
  ctrl[6] = 1.0 + in->t; /* theta1's rate index: after the free hinge's six */
  return 0;
}

/* A command sampled at 50 Hz with a delay of 2 steps of 0.005 s: computed at steps 0, 4, 8,
 * ..., written at 2, 6, 10, ... and held between. */
static void test_hold_and_delay(void) {
  write_file("body.yaml", model_text);
  write_file("hold.yaml", "format: flexmb-scenario\nversion: 1\nmodel: body.yaml\nt_final: 0.2\n"
                          "dt: 0.005\nintegrator: rk4\n"
                          "controller: {rate_hz: 50, delay: 0.01}\n");
  fmb_run_options ro;
  fmb_run_options_default(&ro);
  ro.controller = step_controller;
  ctrl_calls = 0;
  fmb_trace *tr = run("hold.yaml", "hold.csv", &ro, FMB_OK, NULL);
  if (!tr)
    return;
  int c = fmb_trace_find(tr, "tau_theta1"), bad = 0;
  CHECK(c >= 0 && tr->nrows == 41);
  for (long k = 0; c >= 0 && k < tr->nrows; k++) {
    long s = k < 2 ? -1 : ((k - 2) / 4) * 4; /* the sample whose command is held at k */
    double want = s < 0 ? 0.0 : 1.0 + (double)s * 0.005;
    if (tr->v[k * tr->ncols + c] != want) {
      printf("  row %ld: tau_theta1 %.17g, expected %.17g\n", k, tr->v[k * tr->ncols + c], want);
      bad++;
    }
  }
  CHECK(bad == 0);
  CHECK(ctrl_calls == 11); /* steps 0, 4, ..., 40 */
  fmb_trace_free(tr);
  /* a period that is not a whole number of steps is refused */
  write_file("bad_rate.yaml", "format: flexmb-scenario\nversion: 1\nmodel: body.yaml\n"
                              "t_final: 0.2\ndt: 0.005\nintegrator: rk4\n"
                              "sensors: {g: {type: gyro, rate_hz: 30}}\n");
  run("bad_rate.yaml", "bad.csv", NULL, FMB_ERR_INPUT, "not a whole number of steps");
}

static const char *noisy_text =
    "format: flexmb-scenario\nversion: 1\nmodel: body.yaml\nt_final: 2\ndt: 0.01\n"
    "integrator: rk4\ninitial: {dgammabase: 0.01, dtheta1: 0.2}\n"
    "sensors:\n  seed: %d\n"
    "  gyro1: {type: gyro, rate_hz: 50, arw: 1e-5, bias_instability: 1e-5, quantization: 1e-7}\n"
    "  st1: {type: star_tracker, rate_hz: 10, delay: 0.02, noise: [1e-5, 1e-5, 5e-5], outages: "
    "[[0.5, 0.8]]}\n"
    "  enc1: {type: encoder, coord: theta1, rate_hz: 100, resolution: 1e-4}\n"
    "controller: {rate_hz: 50, delay: 0.02, attitude: {kp: 100, kd: 200, star_tracker: st1, gyro: "
    "gyro1}}\n";

static int same_values(const fmb_trace *a, const fmb_trace *b) {
  return a && b && a->nrows == b->nrows && a->ncols == b->ncols &&
         !memcmp(a->v, b->v, sizeof(double) * (size_t)(a->nrows * a->ncols));
}

/* Two runs with one seed give the same CSV to the last bit; another seed another. */
static void test_reproducible(void) {
  write_file("body.yaml", model_text);
  char text[2048];
  snprintf(text, sizeof text, noisy_text, 7);
  write_file("seed7.yaml", text);
  snprintf(text, sizeof text, noisy_text, 8);
  write_file("seed8.yaml", text);
  fmb_trace *a = run("seed7.yaml", "a.csv", NULL, FMB_OK, NULL);
  fmb_trace *b = run("seed7.yaml", "b.csv", NULL, FMB_OK, NULL);
  fmb_trace *c = run("seed8.yaml", "c.csv", NULL, FMB_OK, NULL);
  CHECK(same_values(a, b));
  CHECK(a && c && !same_values(a, c));
  if (a) {
    int v = fmb_trace_find(a, "st1_valid");
    CHECK(v >= 0);
    /* the outage [0.5, 0.8): samples at 0.5 .. 0.7 invalid, published 0.02 s later */
    for (long k = 0; v >= 0 && k < a->nrows; k++) {
      double t = a->v[k * a->ncols + a->tcol];
      int want = !(t >= 0.52 - 1e-9 && t < 0.82 - 1e-9) && t >= 0.02 - 1e-9;
      CHECK(a->v[k * a->ncols + v] == want);
    }
  }
  fmb_trace_free(a);
  fmb_trace_free(b);
  fmb_trace_free(c);
}

/* The attitude PD on a free rigid body (J_z = 300 kg m^2) after a rate disturbance of
 * 0.01 rad/s about z, designed for omega_n = 0.5 rad/s and zeta = 0.3 (kp = J omega_n^2,
 * kd = 2 zeta sqrt(kp J)), sampled at 100 Hz on noise-free sensors: the angle's decay
 * between successive peaks (logarithmic decrement) and its period against the design. */
static void test_attitude_pd(void) {
  const double J = 300, wn = 0.5, zeta = 0.3, kp = J * wn * wn, kd = 2 * zeta * sqrt(kp * J);
  write_file("one.yaml", "format: flexmb-model\nversion: 1\nname: one\n"
                         "bodies:\n  - {name: base, mass: 500, inertia: [100, 200, 300]}\n"
                         "hinges:\n  - {name: H0, type: free, parent: B0, child: base}\n");
  char text[1024];
  snprintf(text, sizeof text,
           "format: flexmb-scenario\nversion: 1\nmodel: one.yaml\nt_final: 40\ndt: 0.01\n"
           "integrator: rk4\ninitial: {dgammabase: 0.01}\n"
           "sensors:\n  g: {type: gyro, rate_hz: 100}\n  s: {type: star_tracker, rate_hz: 100}\n"
           "controller: {rate_hz: 100, attitude: {kp: %.17g, kd: %.17g, star_tracker: s, gyro: "
           "g}}\n",
           kp, kd);
  write_file("pd.yaml", text);
  fmb_trace *tr = run("pd.yaml", "pd.csv", NULL, FMB_OK, NULL);
  if (!tr)
    return;
  int c = fmb_trace_find(tr, "gammabase");
  double tp[4], xp[4];
  int np = 0;
  for (long k = 1; c >= 0 && k + 1 < tr->nrows && np < 4; k++) {
    const double *x = tr->v + c;
    double a = x[(k - 1) * tr->ncols], b = x[k * tr->ncols], d = x[(k + 1) * tr->ncols];
    if (fabs(b) > fabs(a) && fabs(b) >= fabs(d)) { /* an extremum: refine by a parabola */
      double den = a - 2 * b + d, s = den != 0 ? 0.5 * (a - d) / den : 0;
      tp[np] = tr->v[k * tr->ncols + tr->tcol] + s * 0.01;
      xp[np++] = fabs(b - 0.25 * (a - d) * s);
    }
  }
  CHECK(np >= 3);
  if (np >= 3) {
    double delta = log(xp[0] / xp[2]); /* one period: two half-periods of opposite sign */
    double z = delta / sqrt(4 * PI * PI + delta * delta), Td = tp[2] - tp[0];
    double wd = 2 * PI / Td, wd_design = wn * sqrt(1 - zeta * zeta);
    printf("attitude PD: zeta %.5f (design %.5f), omega_d %.5f rad/s (design %.5f)\n", z, zeta, wd,
           wd_design);
    CHECK(fabs(z / zeta - 1) < 0.02);
    CHECK(fabs(wd / wd_design - 1) < 0.01);
  }
  fmb_trace_free(tr);
}

/* A mission's computed-torque joint controller fed by encoders of resolution 0 gives the run
 * fed by the true state bit for bit; with a resolution of 1e-3 rad it differs. */
static fmb_status mission_case(const char *yaml, const char *csv, fmb_trace **tr) {
  char path[256], out[256];
  snprintf(path, sizeof path, "%s/%s", dir, yaml);
  snprintf(out, sizeof out, "%s/%s", dir, csv);
  fmb_error err;
  *tr = NULL;
  fmb_scenario *sc = fmb_scenario_load(path, &err);
  static fmb_mission ms;
  fmb_status st = sc ? fmb_mission_load(sc, &ms, &err) : err.status;
  if (st == FMB_OK) {
    ms.control = FMB_CONTROL_COMPUTED_TORQUE;
    ms.control_dt = 0.01;
    for (int k = 0; k < ms.n_joints; k++)
      ms.kp[k] = 400, ms.kd[k] = 40, ms.tau_max[k] = 500;
    st = fmb_mission_run(sc, &ms, NULL, out, NULL, &err);
  }
  if (st != FMB_OK)
    printf("  (%s)\n", err.msg);
  else
    *tr = fmb_trace_load(out, &err);
  fmb_scenario_free(sc);
  return st;
}

static void write_mission(const char *name, double res, int encoders) {
  char text[4096];
  int n = snprintf(text, sizeof text,
                   "format: flexmb-scenario\nversion: 1\nmodel: %s/models/post_impact_flex.yaml\n"
                   "t_final: 1\ndt: 0.01\nintegrator: gill\n"
                   "initial: {theta1_deg: 60, theta2_deg: 90, theta4_deg: -60, theta6_deg: -30, "
                   "theta7_deg: 110}\n"
                   "mission:\n  joints: [theta1, theta2, theta3, theta4, theta5, theta6, theta7]\n"
                   "  plan: {type: joint, profile: cubic, duration: 30, final_deg: [90, 90, -80, "
                   "-100, 90, 0, 90]}\n"
                   "  hold: [q2, q3, q11, q12]\nsensors:\n",
                   FLEXMB_SOURCE_DIR);
  for (int j = 1; j <= 7; j++)
    n += snprintf(text + n, sizeof text - (size_t)n,
                  "  enc%d: {type: encoder, coord: theta%d, rate_hz: 100, resolution: %g}\n", j, j,
                  res);
  if (encoders)
    snprintf(text + n, sizeof text - (size_t)n, "controller: {joints: encoders}\n");
  write_file(name, text);
}

static void test_mission_encoders(void) {
  write_mission("m_true.yaml", 0, 0);
  write_mission("m_enc.yaml", 0, 1);
  write_mission("m_res.yaml", 1e-3, 1);
  fmb_trace *a, *b, *c;
  CHECK(mission_case("m_true.yaml", "m_true.csv", &a) == FMB_OK);
  CHECK(mission_case("m_enc.yaml", "m_enc.csv", &b) == FMB_OK);
  CHECK(mission_case("m_res.yaml", "m_res.csv", &c) == FMB_OK);
  CHECK(a && fmb_trace_find(a, "enc3") >= 0 && fmb_trace_find(a, "enc3_rate") >= 0);
  CHECK(same_values(a, b));
  CHECK(a && c && !same_values(a, c));
  if (a && c) {
    int j = fmb_trace_find(a, "tau_theta2");
    double d = 0;
    for (long k = 0; j >= 0 && k < a->nrows; k++)
      d = fmax(d, fabs(a->v[k * a->ncols + j] - c->v[k * c->ncols + j]));
    printf("encoders of 1e-3 rad: tau_theta2 differs by up to %.4g N m\n", d);
    CHECK(d > 0);
  }
  fmb_trace_free(a);
  fmb_trace_free(b);
  fmb_trace_free(c);
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/flexmb_gnc_XXXXXX");
  CHECK(mkdtemp(dir) != NULL);
  RUN_CASE(test_streams());
  RUN_CASE(test_gyro_arw());
  RUN_CASE(test_gyro_bias());
  RUN_CASE(test_quantization());
  RUN_CASE(test_star_tracker());
  RUN_CASE(test_hold_and_delay());
  RUN_CASE(test_reproducible());
  RUN_CASE(test_attitude_pd());
  RUN_CASE(test_mission_encoders());
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0)
    fprintf(stderr, "could not remove %s\n", dir);
  TEST_MAIN_END();
}
