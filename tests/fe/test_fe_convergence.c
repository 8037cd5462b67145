/* Mesh convergence (second order for MITC4 with lumped masses) and the converged
 * root-clamped frequencies of spec conventions §4 for both Table 2 wings, within 1%. */
#include "fe_test.h"

static void test_order(void) {
  /* robot wing, first torsion mode (3rd) and 5th mode on meshes h, h/2, h/4 */
  double f[3][5];
  int nx[3] = {4, 8, 16};
  for (int k = 0; k < 3; k++) {
    fmb_fe_modes *r = fe_test_wing(0, nx[k], 4 * nx[k], FMB_FE_BC_ROOT_CLAMPED, 0, 5);
    CHECK(r != NULL);
    if (!r)
      return;
    for (int i = 0; i < 5; i++)
      f[k][i] = r->freq_hz[i];
    fmb_fe_modes_free(r);
  }
  for (int i = 2; i < 5; i += 2) {
    double d1 = f[1][i] - f[0][i], d2 = f[2][i] - f[1][i];
    double order = log(fabs(d1 / d2)) / log(2.0);
    printf("mode %d: %.5f %.5f %.5f Hz on %dx%d, %dx%d, %dx%d: observed order %.2f\n", i + 1,
           f[0][i], f[1][i], f[2][i], nx[0], 4 * nx[0], nx[1], 4 * nx[1], nx[2], 4 * nx[2], order);
    CHECK(d1 > 0.0 && d2 > 0.0); /* monotone from below */
    CHECK(order > 1.6 && order < 2.6);
  }
}

static void test_spec_values(void) {
  /* conventions §4: converged FE of the plate clamped along its whole root edge */
  const double spec[2][5] = {{0.850, 5.315, 6.560, 14.92, 20.30},
                             {0.2517, 1.577, 3.524, 4.421, 8.684}};
  const fmb_fe_mode_type types[5] = {FMB_FE_MODE_BENDING, FMB_FE_MODE_BENDING, FMB_FE_MODE_TORSION,
                                     FMB_FE_MODE_BENDING, FMB_FE_MODE_BENDING};
  for (int w = 0; w < 2; w++) {
    fmb_fe_modes *r = fe_test_wing(w, 16, w ? 112 : 64, FMB_FE_BC_ROOT_CLAMPED, 0, 5);
    CHECK(r != NULL);
    if (!r)
      return;
    for (int i = 0; i < 5; i++) {
      printf("%s wing mode %d: %.5f Hz (%s), spec %.4g Hz (%+.2f%%)\n", w ? "target" : "robot",
             i + 1, r->freq_hz[i], fmb_fe_mode_type_name(r->type[i]), spec[w][i],
             100 * (r->freq_hz[i] / spec[w][i] - 1));
      CHECK_NEAR(r->freq_hz[i] / spec[w][i], 1.0, 0.01);
      /* converged as far as rounding allows: residual at its floor eps |K||phi| / |K phi| */
      CHECK(r->residual[i] < 1e-5 && r->residual[i] <= 2.0 * r->residual_floor[i] + 1e-10);
    }
    for (int i = 0; i < 3; i++)
      CHECK(r->type[i] == types[i]);
    /* robot 4th/5th: 3rd bending, 2nd torsion; target: 3rd bending, 4th bending */
    CHECK(r->type[3] == FMB_FE_MODE_BENDING);
    CHECK(r->type[4] == (w ? FMB_FE_MODE_BENDING : FMB_FE_MODE_TORSION));
    fmb_fe_modes_free(r);
  }
}

int main(void) {
  RUN_CASE(test_order());
  RUN_CASE(test_spec_values());
  TEST_MAIN_END();
}
