/* Planner (src/mission/planner.c): boundary conditions and coefficients of the cubic (eq. 126-128)
 * and quintic (eq. 136-138, a5 with the corrected sign) polynomials, the circle of
 * eq. 129-133 and its derivatives, and the C2 splines through sampled trajectories. */
#include <math.h>
#include <string.h>

#include "flexmb/mission.h"
#include "testutil.h"

static const double PI = 3.14159265358979323846;

int main(void) {
  /* eq. 128: a0 = x0, a1 = 0, a2 = 3 dx / tf^2, a3 = -2 dx / tf^3 */
  fmb_poly p;
  double x0 = 60 * PI / 180, xf = 90 * PI / 180, tf = 30, dx = xf - x0, x, xd, xdd;
  fmb_poly_init(&p, FMB_PROFILE_CUBIC, x0, xf, tf);
  CHECK_NEAR(p.c[0], x0, 1e-15);
  CHECK_NEAR(p.c[1], 0, 0);
  CHECK_NEAR(p.c[2], 3 * dx / (tf * tf), 1e-15);
  CHECK_NEAR(p.c[3], -2 * dx / (tf * tf * tf), 1e-15);
  CHECK_NEAR(p.c[4], 0, 0);
  fmb_poly_eval(&p, 0, &x, &xd, &xdd);
  CHECK_NEAR(x, x0, 1e-15);
  CHECK_NEAR(xd, 0, 1e-15);
  CHECK_NEAR(xdd, 6 * dx / (tf * tf), 1e-15); /* a cubic starts with a jump of acceleration */
  fmb_poly_eval(&p, tf, &x, &xd, &xdd);
  CHECK_NEAR(x, xf, 1e-14);
  CHECK_NEAR(xd, 0, 1e-15);
  CHECK_NEAR(xdd, -6 * dx / (tf * tf), 1e-14);
  fmb_poly_eval(&p, tf + 1, &x, &xd, &xdd); /* held after the motion */
  CHECK(x == xf && xd == 0 && xdd == 0);
  fmb_poly_eval(&p, -1, &x, &xd, &xdd);
  CHECK(x == x0 && xd == 0 && xdd == 0);
  fmb_poly_eval(&p, tf / 2, &x, NULL, NULL);
  CHECK_NEAR(x, 0.5 * (x0 + xf), 1e-14);

  /* eq. 138 with a5 = +6 (phi_f - phi_0) / tf^5 (conventions §6): eq. 136 holds */
  double f0 = 2 * PI, ff = 0, T = 75;
  fmb_poly_init(&p, FMB_PROFILE_QUINTIC, f0, ff, T);
  CHECK_NEAR(p.c[3], 10 * (ff - f0) / pow(T, 3), 1e-15);
  CHECK_NEAR(p.c[4], -15 * (ff - f0) / pow(T, 4), 1e-15);
  CHECK_NEAR(p.c[5], 6 * (ff - f0) / pow(T, 5), 1e-18);
  CHECK(p.c[5] < 0); /* phi decreases: the printed minus sign would make it positive... */
  fmb_poly_eval(&p, 0, &x, &xd, &xdd);
  CHECK_NEAR(x, f0, 1e-15);
  CHECK_NEAR(xd, 0, 1e-15);
  CHECK_NEAR(xdd, 0, 1e-15);
  fmb_poly_eval(&p, T, &x, &xd, &xdd);
  CHECK_NEAR(x, ff, 1e-12);
  CHECK_NEAR(xd, 0, 1e-13);
  CHECK_NEAR(xdd, 0, 1e-13);
  /* ...and the printed a5 = -6 dphi/tf^5 would miss phi_f by 12 dphi (a wrong end point) */
  double wrong = p.c[0] + p.c[3] * pow(T, 3) + p.c[4] * pow(T, 4) - p.c[5] * pow(T, 5);
  CHECK(fabs(wrong - ff) > 1.0);
  /* derivatives agree with central differences inside */
  for (double t = 3; t < T; t += 7.1) {
    double xp, xm, dp, dm, h = 1e-4;
    fmb_poly_eval(&p, t, &x, &xd, &xdd);
    fmb_poly_eval(&p, t + h, &xp, &dp, NULL);
    fmb_poly_eval(&p, t - h, &xm, &dm, NULL);
    CHECK_NEAR(xd, (xp - xm) / (2 * h), 1e-9);
    CHECK_NEAR(xdd, (dp - dm) / (2 * h), 1e-9);
  }

  /* eq. 129-133: phi = 360 deg puts the point at P_t0 = [4.7, 3.95, 2.0] (eq. 132) */
  fmb_circle c = {{4.7, 3.95, 1.0}, 1.0, p};
  double pc[3], v[3], a[3];
  fmb_circle_eval(&c, 0, pc, v, a);
  CHECK_NEAR(pc[0], 4.7, 1e-15);
  CHECK_NEAR(pc[1], 3.95, 1e-14);
  CHECK_NEAR(pc[2], 2.0, 1e-15);
  CHECK_NEAR(fabs(v[1]) + fabs(v[2]) + fabs(a[1]) + fabs(a[2]), 0, 1e-15);
  double maxr = 0;
  for (double t = 0.5; t < T; t += 2.3) {
    double pp[3], pm[3], vp[3], vm[3], h = 1e-4;
    fmb_circle_eval(&c, t, pc, v, a);
    fmb_circle_eval(&c, t + h, pp, vp, NULL);
    fmb_circle_eval(&c, t - h, pm, vm, NULL);
    for (int i = 0; i < 3; i++) {
      CHECK_NEAR(v[i], (pp[i] - pm[i]) / (2 * h), 1e-8);
      CHECK_NEAR(a[i], (vp[i] - vm[i]) / (2 * h), 1e-8);
    }
    double dy = pc[1] - 3.95, dz = pc[2] - 1.0;
    maxr = fmax(maxr, fabs(sqrt(dy * dy + dz * dz) - 1.0));
    CHECK_NEAR(pc[0], 4.7, 0);
  }
  CHECK(maxr < 1e-14);

  /* splines: a cubic sampled exactly with its end slopes is reproduced exactly */
  enum { N = 31 };
  double h = 0.5, vals[N * 2], s0[2], s1[2];
  for (int i = 0; i < N; i++) {
    double t = h * i;
    vals[2 * i] = 1 + 2 * t - 0.3 * t * t + 0.01 * t * t * t;
    vals[2 * i + 1] = sin(t);
  }
  s0[0] = 2, s1[0] = 2 - 0.6 * 15 + 0.03 * 225;
  s0[1] = 1, s1[1] = cos(15.0);
  fmb_spline *sp = fmb_spline_create(N, 2, h, vals, s0, s1);
  CHECK(sp != NULL);
  CHECK_NEAR(fmb_spline_duration(sp), 15, 1e-14);
  double e0 = 0, e1 = 0, e2 = 0, es = 0, y[2], yd[2], ydd[2];
  for (double t = 0; t <= 15; t += 0.0371) {
    fmb_spline_eval(sp, t, y, yd, ydd);
    e0 = fmax(e0, fabs(y[0] - (1 + 2 * t - 0.3 * t * t + 0.01 * t * t * t)));
    e1 = fmax(e1, fabs(yd[0] - (2 - 0.6 * t + 0.03 * t * t)));
    e2 = fmax(e2, fabs(ydd[0] - (-0.6 + 0.06 * t)));
    es = fmax(es, fabs(y[1] - sin(t)));
  }
  CHECK(e0 < 1e-12 && e1 < 1e-12 && e2 < 1e-11);
  CHECK(es < 1e-3); /* O(h^4) for a smooth function */
  /* C2: continuity of the acceleration across a knot */
  double ya[2], yb[2];
  fmb_spline_eval(sp, 5.0 - 1e-9, NULL, NULL, ya);
  fmb_spline_eval(sp, 5.0 + 1e-9, NULL, NULL, yb);
  CHECK_NEAR(ya[1], yb[1], 1e-7);
  /* knots are interpolated, and held outside */
  fmb_spline_eval(sp, 7.5, y, NULL, NULL);
  CHECK_NEAR(y[1], sin(7.5), 1e-15);
  fmb_spline_eval(sp, 20, y, yd, ydd);
  CHECK(y[1] == vals[2 * (N - 1) + 1] && yd[1] == 0 && ydd[1] == 0);
  fmb_spline_free(sp);
  /* a refused spline says why */
  fmb_error err;
  CHECK(fmb_spline_create_err(1, 2, h, vals, NULL, NULL, &err) == NULL);
  CHECK(err.status == FMB_ERR_INPUT && strstr(err.msg, "n_samples = 1") != NULL);
  CHECK(fmb_spline_create_err(N, 2, -1.0, vals, NULL, NULL, &err) == NULL);
  CHECK(err.status == FMB_ERR_INPUT && strstr(err.msg, "h = -1") != NULL);
  CHECK(fmb_spline_create_err(N, 2, h, NULL, NULL, NULL, &err) == NULL);
  CHECK(err.status == FMB_ERR_INPUT && strstr(err.msg, "values NULL") != NULL);
  CHECK(fmb_spline_create(N, 0, h, vals, NULL, NULL) == NULL);
  sp = fmb_spline_create_err(N, 2, h, vals, s0, s1, &err);
  CHECK(sp != NULL);
  fmb_spline_free(sp);
  CHECK(fmb_spline_create(1, 1, 1.0, vals, NULL, NULL) == NULL);
  TEST_MAIN_END();
}
