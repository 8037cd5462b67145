/* Published references: Leissa's cantilever square plate (NASA SP-160, 1969; nu = 0.3) and
 * the Euler-Bernoulli limit of a slender cantilever plate, within 1% on converged meshes. */
#include "fe_test.h"

/* Frequency parameter lambda = omega a^2 sqrt(rho c / D). */
static double lambda_of(double f_hz, double a, double rho, double c, double E, double nu) {
  double D = E * c * c * c / (12.0 * (1.0 - nu * nu));
  return 2.0 * fe_test_pi * f_hz * a * a * sqrt(rho * c / D);
}

static void test_leissa_square_cantilever(void) {
  /* thin square plate (c/a = 0.0025), clamped along one edge, the rest free */
  const double leissa[5] = {3.492, 8.525, 21.43, 27.33, 31.11};
  double a = 10.0, c = 0.025, rho = 30.0, E = 8e9, nu = 0.3;
  fmb_fe_modes *r = fe_test_solve(a, a, c, rho, E, nu, 32, 32, FMB_FE_BC_ROOT_CLAMPED, 0, 5);
  CHECK(r != NULL);
  if (!r)
    return;
  for (int i = 0; i < 5; i++) {
    double lam = lambda_of(r->freq_hz[i], a, rho, c, E, nu);
    printf("Leissa square cantilever mode %d: lambda %.4f (SP-160 %.4g, %+.2f%%), %s, "
           "residual %.1e\n",
           i + 1, lam, leissa[i], 100 * (lam / leissa[i] - 1), fmb_fe_mode_type_name(r->type[i]),
           r->residual[i]);
    CHECK_NEAR(lam / leissa[i], 1.0, 0.01);
    CHECK(r->residual[i] < 1e-6);
  }
  CHECK(r->type[0] == FMB_FE_MODE_BENDING);
  CHECK(r->type[1] == FMB_FE_MODE_TORSION);
  CHECK(fmb_fe_normalization_error(r) < 1e-10);
  fmb_fe_modes_free(r);
}

static void test_euler_bernoulli_limit(void) {
  /* slender plate L/w = 20: out-of-plane modes -> beam with EI = E w c^3/12 (free long
   * edges: uniaxial stress, E not E/(1-nu^2)); the first in-plane mode -> beam with
   * EI = E c w^3/12, which checks the membrane element. */
  const double beta_l[3] = {1.8751040687119611, 4.6940911329741746, 7.8547574382376126};
  double L = 10.0, w = 0.5, c = 0.025, rho = 30.0, E = 8e9, nu = 0.3;
  fmb_fe_modes *r = fe_test_solve(L, w, c, rho, E, nu, 4, 80, FMB_FE_BC_ROOT_CLAMPED, 0, 4);
  CHECK(r != NULL);
  if (!r)
    return;
  for (int i = 0; i < 3; i++) {
    double f_eb = beta_l[i] * beta_l[i] / (2 * fe_test_pi * L * L) * sqrt(E * c * c / (12 * rho));
    printf("slender cantilever bending mode %d: %.6f Hz, Euler-Bernoulli %.6f Hz (%+.2f%%)\n",
           i + 1, r->freq_hz[i], f_eb, 100 * (r->freq_hz[i] / f_eb - 1));
    CHECK(r->type[i] == FMB_FE_MODE_BENDING);
    CHECK_NEAR(r->freq_hz[i] / f_eb, 1.0, 0.01);
  }
  double f_ip = beta_l[0] * beta_l[0] / (2 * fe_test_pi * L * L) * sqrt(E * w * w / (12 * rho));
  printf("slender cantilever in-plane mode: %.6f Hz, Euler-Bernoulli %.6f Hz (%+.2f%%)\n",
         r->freq_hz[3], f_ip, 100 * (r->freq_hz[3] / f_ip - 1));
  CHECK(r->type[3] == FMB_FE_MODE_INPLANE);
  CHECK(r->inplane_share[3] > 0.999999);
  CHECK_NEAR(r->freq_hz[3] / f_ip, 1.0, 0.01);
  fmb_fe_modes_free(r);
}

int main(void) {
  RUN_CASE(test_leissa_square_cantilever());
  RUN_CASE(test_euler_bernoulli_limit());
  TEST_MAIN_END();
}
