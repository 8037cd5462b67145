/* Inverse kinematics relative to O1 (src/mission/inverse_kinematics.c): the forward kinematics of
 * the target frame at eq. 131's Theta0 (conventions §9), the Jacobian against finite differences,
 * and solutions along the circle of eq. 129-133 with bounded position and orientation residuals,
 * the null-space term keeping the redundant arm near its reference configuration. */
#include <math.h>
#include <string.h>

#include "flexmb/mission.h"
#include "testmodels.h"
#include "testutil.h"

static const double D2R = 3.14159265358979323846 / 180.0;

int main(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  CHECK(m != NULL);
  if (!m)
    TEST_MAIN_END();
  int iy[7];
  for (int k = 0; k < 7; k++) {
    char nm[16];
    snprintf(nm, sizeof nm, "theta%d", k + 1);
    iy[k] = fmb_model_find_coord(m, nm);
  }
  /* the target centroid C'10 = C10 + A10 [0, 0, 0.44 + 1.8] (b10, then P1 [1.8, 0, 0]) */
  int b10 = fmb_model_find_body(m, "B10");
  double off[3] = {0, 0, 2.24}, P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0};
  fmb_error err;
  fmb_ik *ik = fmb_ik_create(m, 7, iy, b10, off, P1, &err);
  CHECK(ik != NULL);
  double th0[7] = {7.675, 90.372, -86.418, 98.283, 75.378, -97.684, 87.218}, q0[7];
  for (int k = 0; k < 7; k++)
    q0[k] = th0[k] * D2R;
  double p[3], R[9];
  CHECK(fmb_ik_forward(ik, q0, p, R, &err) == FMB_OK);
  /* conventions §9: target centroid at P_t0 = [4.70, 3.95, 2.00] and its frame parallel to O1 */
  CHECK_NEAR(p[0], 4.70, 2e-4);
  CHECK_NEAR(p[1], 3.95, 2e-4);
  CHECK_NEAR(p[2], 2.00, 2e-4);
  for (int i = 0; i < 9; i++)
    CHECK_NEAR(R[i], (i % 4 == 0), 5e-4);

  /* geometric Jacobian vs finite differences of the position */
  double J[42];
  CHECK(fmb_ik_jacobian(ik, q0, J, &err) == FMB_OK);
  for (int c = 0; c < 7; c++) {
    double qp[7], pp[3], pm[3], h = 1e-5;
    memcpy(qp, q0, sizeof qp);
    qp[c] += h;
    fmb_ik_forward(ik, qp, pp, NULL, &err);
    qp[c] -= 2 * h;
    fmb_ik_forward(ik, qp, pm, NULL, &err);
    for (int i = 0; i < 3; i++)
      CHECK_NEAR(J[i * 7 + c], (pp[i] - pm[i]) / (2 * h), 1e-8);
    /* angular rows are unit joint axes for revolute joints */
    double n = sqrt(J[21 + c] * J[21 + c] + J[28 + c] * J[28 + c] + J[35 + c] * J[35 + c]);
    CHECK_NEAR(n, 1.0, 1e-8);
  }

  /* the circle of eq. 129-133, orientation held at the start: residuals stay bounded */
  fmb_circle circ = {{4.7, 3.95, 1.0}, 1.0, {{0}, 0, 0, 0}};
  fmb_poly_init(&circ.phi, FMB_PROFILE_QUINTIC, 2 * 3.14159265358979323846, 0, 75);
  fmb_ik_options o;
  fmb_ik_options_default(&o);
  double q[7], qref[7], Rd[9], pd[3], maxp = 0, maxr = 0, maxdq = 0, qprev[7];
  memcpy(Rd, R, sizeof Rd);
  memcpy(q, q0, sizeof q);
  fmb_ik_result res;
  fmb_circle_eval(&circ, 0, pd, NULL, NULL);
  CHECK(fmb_ik_solve(ik, pd, Rd, q0, q, &o, &res, &err) == FMB_OK);
  CHECK(res.converged);
  /* the start solution differs from eq. 131 only by the paper's rounding */
  for (int k = 0; k < 7; k++)
    CHECK_NEAR(q[k], q0[k], 1e-3);
  memcpy(qref, q, sizeof q);
  memcpy(qprev, q, sizeof q);
  int fails = 0;
  for (double t = 0.5; t <= 75.0 + 1e-9; t += 0.5) {
    fmb_circle_eval(&circ, t, pd, NULL, NULL);
    if (fmb_ik_solve(ik, pd, Rd, qref, q, &o, &res, &err) != FMB_OK)
      fails++;
    fmb_ik_forward(ik, q, p, R, &err);
    double e[3] = {p[0] - pd[0], p[1] - pd[1], p[2] - pd[2]};
    maxp = fmax(maxp, sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
    maxr = fmax(maxr, res.rot_residual);
    for (int k = 0; k < 7; k++)
      maxdq = fmax(maxdq, fabs(q[k] - qprev[k]));
    memcpy(qprev, q, sizeof q);
  }
  printf("circle IK: max position residual %.3g m, orientation %.3g rad, max joint step %.3g "
         "rad per 0.5 s\n",
         maxp, maxr, maxdq);
  CHECK(fails == 0);
  CHECK(maxp < 1e-9);
  CHECK(maxr < 1e-9);
  CHECK(maxdq < 0.1); /* a continuous branch: no jumps between neighbouring samples */
  /* back at phi = 0 the null-space term returns the arm to its start (same target pose) */
  for (int k = 0; k < 7; k++)
    CHECK_NEAR(q[k], qref[k], 1e-6);

  /* out of reach: reported, not silently wrong */
  double far[3] = {20, 0, 0};
  memcpy(q, q0, sizeof q);
  o.max_iter = 50;
  CHECK(fmb_ik_solve(ik, far, Rd, NULL, q, &o, &res, &err) == FMB_ERR_NUMERIC);
  CHECK(!res.converged && res.pos_residual > 1);
  CHECK(strstr(err.msg, "did not converge") != NULL);
  int bad = 99;
  CHECK(fmb_ik_create(m, 1, &bad, b10, off, NULL, &err) == NULL);
  fmb_ik_free(ik);
  fmb_model_free(m);
  TEST_MAIN_END();
}
