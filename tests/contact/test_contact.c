/* Contact force laws (src/contact/contact.c) on a case with a known solution: a rigid ball (free
 * hinge) hitting a fixed wall (a box on B0) at v0, integrated by flexmb with the contact
 * wrench from the input callback. Checked against the exact solutions:
 *   Hertz (Hunt-Crossley, alpha = 0): restitution 1, contact time 2.9432 d_max / v0,
 *       d_max = (5 m v0^2 / (4 k))^(2/5);
 *   Hunt-Crossley: exit speed from g(beta v0) = g(-beta v1), g(u) = u - ln(1 + u);
 *   spring-damper (clamped at F = 0): the damped oscillator until k d + c dd = 0;
 * and friction: a ball sliding along the wall under a constant normal push decelerates at
 * mu F_n / m. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexmb/collision.h"
#include "testutil.h"

typedef struct {
  const fmb_model *m;
  fmb_data *d;
  fmb_contact_pair pair;
  double push; /* constant force on the ball towards the wall (-x), N */
  double fn;
} ball_ctx;

static int inputs(double t, const double *state, double *tau, double *wrench, void *user) {
  ball_ctx *c = user;
  (void)t, (void)state, (void)tau;
  fmb_contact_result res;
  fmb_error err;
  if (fmb_contact_pair_eval(c->m, c->d, &c->pair, NULL, wrench, &res, &err) != FMB_OK)
    return -1;
  c->fn = res.fn;
  wrench[0] -= c->push;
  return 0;
}

static fmb_model *ball_model(double mass) {
  fmb_body_spec b;
  memset(&b, 0, sizeof b);
  snprintf(b.name, sizeof b.name, "ball");
  b.mass = mass;
  b.inertia[0] = b.inertia[4] = b.inertia[8] = 0.4 * mass * 0.1 * 0.1;
  fmb_hinge_spec h;
  memset(&h, 0, sizeof h);
  snprintf(h.name, sizeof h.name, "H1");
  h.type = FMB_HINGE_FREE;
  snprintf(h.parent, sizeof h.parent, "B0");
  snprintf(h.child, sizeof h.child, "ball");
  h.D0[0] = h.D0[4] = h.D0[8] = 1;
  static const char *c[6] = {"x", "y", "z", "al", "be", "ga"};
  for (int k = 0; k < 6; k++)
    snprintf(h.coord[k], FMB_NAME_MAX, "%s", c[k]);
  fmb_model_spec s;
  memset(&s, 0, sizeof s);
  snprintf(s.name, sizeof s.name, "ball");
  s.n_bodies = 1, s.bodies = &b, s.n_hinges = 1, s.hinges = &h;
  fmb_error err;
  return fmb_model_compile(&s, &err);
}

typedef struct {
  double v_out;    /* rebound speed */
  double duration; /* contact time, crossings interpolated */
  double max_depth;
  double slide_v; /* final tangential speed (friction case) */
} impact;

/* Ball of radius 0.1 at x = 0.1 + gap moving at -v0 into the wall face x = 0. */
static impact run(const fmb_contact_law *law, double mass, double v0, double vt, double push,
                  double dt, double t_end) {
  impact out = {0, 0, 0, 0};
  fmb_model *m = ball_model(mass);
  CHECK(m != NULL);
  if (!m)
    return out;
  fmb_error err;
  fmb_data *d = fmb_data_create(m, NULL, &err);
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_RK4, fmb_model_nstate(m));
  static fmb_shape ball, wall;
  memset(&ball, 0, sizeof ball);
  ball.kind = FMB_SHAPE_SPHERE, ball.radius = 0.1;
  ball.R[0] = ball.R[4] = ball.R[8] = 1;
  wall = ball;
  wall.kind = FMB_SHAPE_BOX, wall.radius = 0;
  wall.half[0] = 1, wall.half[1] = wall.half[2] = 5;
  wall.pos[0] = -1; /* face at x = 0 */
  ball_ctx c = {m, d, {&wall, -1, &ball, 0, *law}, push, 0};
  fmb_data_set_input(d, inputs, &c);
  double *s = fmb_data_state(d);
  int ny = fmb_model_ny(m);
  double gap = push > 0 ? 0.0 : 1e-3;
  s[0] = 0.1 + gap - (push > 0 ? push / law->stiffness : 0); /* friction: at rest on it */
  s[ny + 0] = -v0;
  s[ny + 1] = vt;
  double t_in = -1, t_out = -1, prev_depth = -gap;
  for (double t = 0; t < t_end; t += dt) {
    if (fmb_step(m, d, st, dt, &err) != FMB_OK) {
      CHECK(0);
      break;
    }
    double depth = 0.1 - s[0]; /* penetration of the ball into x < 0 */
    if (depth > out.max_depth)
      out.max_depth = depth;
    if (prev_depth <= 0 && depth > 0 && t_in < 0)
      t_in = t + dt * (-prev_depth) / (depth - prev_depth);
    if (prev_depth > 0 && depth <= 0 && t_in >= 0 && t_out < 0) {
      t_out = t + dt * prev_depth / (prev_depth - depth);
      out.v_out = s[ny + 0];
    }
    prev_depth = depth;
  }
  out.duration = t_out - t_in;
  out.slide_v = s[ny + 1];
  fmb_stepper_free(st);
  fmb_data_free(d);
  fmb_model_free(m);
  return out;
}

static double g(double u) {
  return u - log1p(u);
}

static void hertz(void) {
  fmb_contact_law law;
  fmb_contact_law_default(&law);
  law.stiffness = 1e6, law.exponent = 1.5, law.damping = 0;
  double m = 2.0, v0 = 0.5;
  impact r = run(&law, m, v0, 0, 0, 2e-6, 0.03);
  double dmax = pow(5 * m * v0 * v0 / (4 * law.stiffness), 0.4);
  double tc = 2.9432 * dmax / v0; /* 2 int_0^1 dx / sqrt(1 - x^(5/2)) = 2.94320 */
  printf("Hertz: e = %.8f, duration %.6g s (exact %.6g), d_max %.6g m (exact %.6g)\n", r.v_out / v0,
         r.duration, tc, r.max_depth, dmax);
  CHECK_NEAR(r.v_out / v0, 1.0, 1e-6);
  CHECK_NEAR(r.duration / tc, 1.0, 2e-4);
  CHECK_NEAR(r.max_depth / dmax, 1.0, 1e-4);
}

static void hunt_crossley(void) {
  fmb_contact_law law;
  fmb_contact_law_default(&law);
  law.stiffness = 1e6, law.exponent = 1.5, law.damping = 0.4;
  double m = 2.0, v0 = 0.5, beta = 1.5 * law.damping;
  impact r = run(&law, m, v0, 0, 0, 2e-6, 0.03);
  /* exact exit speed: g(beta v0) = g(-beta v1), v1 in (0, v0), by bisection */
  double lo = 0, hi = v0, target = g(beta * v0);
  for (int it = 0; it < 200; it++) {
    double mid = 0.5 * (lo + hi);
    if (g(-beta * mid) < target)
      lo = mid;
    else
      hi = mid;
  }
  double e = 0.5 * (lo + hi) / v0;
  printf("Hunt-Crossley: e = %.8f (exact %.8f, 1 - alpha v0 = %.4f), duration %.6g s\n",
         r.v_out / v0, e, 1 - law.damping * v0, r.duration);
  CHECK_NEAR(r.v_out / v0, e, 1e-6);
  CHECK(e < 0.9 && e > 0.75);
}

static void spring_damper(void) {
  fmb_contact_law law;
  fmb_contact_law_default(&law);
  law.kind = FMB_CONTACT_SPRING_DAMPER;
  law.stiffness = 1e4, law.damping = 20;
  double m = 1.0, v0 = 0.3;
  double wn = sqrt(law.stiffness / m), zeta = law.damping / (2 * sqrt(law.stiffness * m));
  double wd = wn * sqrt(1 - zeta * zeta);
  /* d(t) = v0/wd e^{-zeta wn t} sin(wd t); contact ends when k d + c dd = 0 */
  double lo = 0.5 * M_PI / wd, hi = M_PI / wd;
  for (int it = 0; it < 200; it++) {
    double t = 0.5 * (lo + hi), ex = exp(-zeta * wn * t);
    double dd = v0 / wd * ex * (wd * cos(wd * t) - zeta * wn * sin(wd * t));
    double f = law.stiffness * v0 / wd * ex * sin(wd * t) + law.damping * dd;
    if (f > 0)
      lo = t;
    else
      hi = t;
  }
  double tc = 0.5 * (lo + hi), ex = exp(-zeta * wn * tc);
  double d_end = v0 / wd * ex * sin(wd * tc);
  double v_end = v0 / wd * ex * (wd * cos(wd * tc) - zeta * wn * sin(wd * tc));
  /* after the force vanishes the ball flies free: it leaves the wall at speed -v_end and
   * crosses d = 0 at tc + d_end / (-v_end) */
  double t_cross = tc + d_end / (-v_end);
  impact r = run(&law, m, v0, 0, 0, 1e-5, 0.2);
  printf("spring-damper: e = %.8f (exact %.8f; unclamped exp(-zeta pi/sqrt(1-zeta^2)) = %.6f), "
         "duration %.6g s (exact %.6g)\n",
         r.v_out / v0, -v_end / v0, exp(-zeta * M_PI / sqrt(1 - zeta * zeta)), r.duration, t_cross);
  /* the force has a kink where it reaches zero, so RK4 is only first order there */
  CHECK_NEAR(r.v_out / v0, -v_end / v0, 1e-4);
  CHECK_NEAR(r.duration, t_cross, 1e-6);
}

/* A ball (I = 2/5 m r^2) sliding along the wall under a constant normal push: friction
 * decelerates the centre at mu F_n / m and spins the ball up until it rolls (after
 * t_r = 2 v0 m / (7 mu F_n)), after which the centre moves at 5/7 v0 — a check of the
 * friction force and of its torque about the body origin. */
static void friction(void) {
  fmb_contact_law law;
  fmb_contact_law_default(&law);
  law.kind = FMB_CONTACT_SPRING_DAMPER;
  law.stiffness = 1e5, law.damping = 500, law.friction = 0.3, law.slip_velocity = 1e-5;
  double m = 1.0, push = 10.0, vt = 0.5, T1 = 0.02, T2 = 0.1;
  double tr = 2 * vt * m / (7 * law.friction * push);
  impact r1 = run(&law, m, 0, vt, push, 1e-5, T1);
  impact r2 = run(&law, m, 0, vt, push, 1e-5, T2);
  printf("friction: v(%.2g s) = %.6f m/s (sliding: %.6f), v(%.2g s) = %.6f (rolling since "
         "%.4f s: %.6f)\n",
         T1, r1.slide_v, vt - law.friction * push / m * T1, T2, r2.slide_v, tr, 5.0 / 7.0 * vt);
  CHECK_NEAR(r1.slide_v, vt - law.friction * push / m * T1, 1e-4);
  CHECK_NEAR(r2.slide_v, 5.0 / 7.0 * vt, 1e-4);
}

static void laws(void) {
  fmb_contact_law law;
  fmb_contact_law_default(&law);
  fmb_error err;
  CHECK(fmb_contact_law_validate(&law, &err) == FMB_OK);
  CHECK(fmb_contact_normal_force(&law, -1e-3, 1) == 0);   /* apart: no force */
  CHECK(fmb_contact_normal_force(&law, 1e-3, -100) == 0); /* never pulls */
  CHECK_NEAR(fmb_contact_normal_force(&law, 1e-2, 0), 1e5 * pow(1e-2, 1.5), 1e-9);
  law.stiffness = -1;
  CHECK(fmb_contact_law_validate(&law, &err) == FMB_ERR_INPUT);
}

int main(void) {
  RUN_CASE(laws());
  RUN_CASE(hertz());
  RUN_CASE(hunt_crossley());
  RUN_CASE(spring_damper());
  RUN_CASE(friction());
  TEST_MAIN_END();
}
