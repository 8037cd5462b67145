/* Hinge kinematics (src/engine/hinges.c): forward kinematics of conventions §9, and the velocity
 * and acceleration recursions (eq. 46-54, 70-75) against finite differences of the positions. */
#include <math.h>
#include <string.h>

#include "engine/model_internal.h"
#include "engine/stages.h"
#include "testkinematics.h"
#include "testmodels.h"
#include "testutil.h"
#include "util/vec3.h"

#define DEG (M_PI / 180.0)

static void test_forward_kinematics(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  CHECK(m != NULL);
  if (!m)
    return;
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  double th[7] = {7.675, 90.372, -86.418, 98.283, 75.378, -97.684, 87.218}; /* eq. 131 */
  double *s = fmb_data_state(d);
  memset(s, 0, sizeof(double) * (size_t)fmb_model_nstate(m));
  for (int k = 0; k < 7; k++) {
    char nm[16];
    snprintf(nm, sizeof nm, "theta%d", k + 1);
    s[fmb_model_find_coord(m, nm)] = th[k] * DEG;
  }
  fmb_outputs o;
  fmb_error err;
  CHECK(fmb_outputs_eval(m, d, &o, &err) == FMB_OK);
  /* conventions §9: end effector at [2.90, 3.95, 2.00] m in O1 (base at the origin, Psi = 0) */
  CHECK_NEAR(o.ee_pos[0], 2.90, 1e-4);
  CHECK_NEAR(o.ee_pos[1], 3.95, 1e-4);
  CHECK_NEAR(o.ee_pos[2], 2.00, 1e-4);
  /* target centroid C'10 = E + A_0,10' [1.8, 0, 0], A_0,10' = A_0,10 P1 */
  double pos[3], A[9];
  int b10 = fmb_model_find_body(m, "B10");
  fmb_data_body_pose(d, b10, pos, A);
  const double P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0};
  double At[9], off[3], c[3];
  m3_mul(At, A, P1);
  double x[3] = {1.8, 0, 0};
  m3_mulv(off, At, x);
  v3_add(c, o.ee_pos, off);
  CHECK_NEAR(c[0], 4.70, 1e-4);
  CHECK_NEAR(c[1], 3.95, 1e-4);
  CHECK_NEAR(c[2], 2.00, 1e-4);
  /* and the target frame is parallel to O1 (to the paper's rounding of the angles) */
  double dev = 0;
  for (int i = 0; i < 9; i++)
    dev = fmax(dev, fabs(At[i] - (i % 4 == 0 ? 1.0 : 0.0)));
  CHECK(dev < 1e-4);
  fmb_data_free(d);
  fmb_model_free(m);
}

static void test_recursions(const char *model) {
  fmb_model *m = tm_load(model);
  CHECK(m != NULL);
  if (!m)
    return;
  double wv, ww, wa;
  tk_check_recursions(m, 1.0, 0.7, &wv, &ww, &wa);
  fprintf(stderr, "%s: worst rel. error v %.2e, omega %.2e, dV/dt %.2e\n", model, wv, ww, wa);
  CHECK(wv < 1e-8);
  CHECK(ww < 1e-8);
  CHECK(wa < 1e-7);
  fmb_model_free(m);
}

int main(void) {
  RUN_CASE(test_forward_kinematics());
  RUN_CASE(test_recursions("models/pre_impact_rigid.yaml"));
  RUN_CASE(test_recursions("models/post_impact_rigid.yaml"));
  TEST_MAIN_END();
}
