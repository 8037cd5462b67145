/* Boundary conditions: free-free (six rigid-body modes at zero, Leissa's free square plate,
 * a repeated pair), root segment (yoke) and point clamps, and input errors. */
#include "fe_test.h"

static void test_free_square(void) {
  /* free square plate, nu = 0.3: frequency parameters from Leissa (NASA SP-160) as
   * tabulated in code_aster SDLS01 (13.49, 19.79, 24.43, 35.02, 35.02); Ritz upper
   * bounds, so a converged FE lies a little below them: 1.5% here */
  const double ref[5] = {13.49, 19.79, 24.43, 35.02, 35.02};
  double a = 10.0, c = 0.025, rho = 30.0, E = 8e9, nu = 0.3;
  double D = E * c * c * c / (12 * (1 - nu * nu));
  fmb_fe_modes *r = fe_test_solve(a, a, c, rho, E, nu, 32, 32, FMB_FE_BC_FREE, 0, 11);
  CHECK(r != NULL);
  if (!r)
    return;
  double f7 = r->freq_hz[6];
  for (int i = 0; i < 6; i++) {
    CHECK(r->type[i] == FMB_FE_MODE_RIGID);
    CHECK(r->freq_hz[i] == 0.0);
    CHECK(fabs(r->omega2[i]) < 1e-7 * (2 * fe_test_pi * f7) * (2 * fe_test_pi * f7));
    CHECK(r->residual[i] < 1e-6);
  }
  printf("free square plate: rigid omega^2 %.1e %.1e %.1e %.1e %.1e %.1e (rad/s)^2\n", r->omega2[0],
         r->omega2[1], r->omega2[2], r->omega2[3], r->omega2[4], r->omega2[5]);
  for (int i = 0; i < 5; i++) {
    double lam = 2 * fe_test_pi * r->freq_hz[6 + i] * a * a * sqrt(rho * c / D);
    printf("free square plate elastic mode %d: lambda %.4f (%s), reference %.4g (%+.2f%%)\n", i + 1,
           lam, fmb_fe_mode_type_name(r->type[6 + i]), ref[i], 100 * (lam / ref[i] - 1));
    CHECK(r->type[6 + i] != FMB_FE_MODE_RIGID);
    CHECK_NEAR(lam / ref[i], 1.0, 0.015);
  }
  /* the 4th/5th elastic modes are a repeated pair (90-degree symmetry) */
  CHECK_NEAR(r->freq_hz[9] / r->freq_hz[10], 1.0, 1e-9);
  CHECK(fmb_fe_normalization_error(r) < 1e-10);
  fmb_fe_modes_free(r);
}

static void test_free_wing(void) {
  fmb_fe_modes *r = fe_test_wing(0, 8, 32, FMB_FE_BC_FREE, 0, 8);
  CHECK(r != NULL);
  if (!r)
    return;
  int rigid = 0;
  for (int i = 0; i < 8; i++)
    rigid += r->type[i] == FMB_FE_MODE_RIGID;
  CHECK(rigid == 6);
  CHECK(r->freq_hz[6] > 1.0);
  CHECK(r->shift < 0.0);
  fmb_fe_modes_free(r);
}

static void test_clamps(void) {
  /* softer supports give lower frequencies: point < segment < whole root; a segment as
   * wide as the plate is the whole root edge */
  fmb_fe_modes *full = fe_test_wing(0, 8, 32, FMB_FE_BC_ROOT_CLAMPED, 0, 5);
  fmb_fe_modes *seg = fe_test_wing(0, 8, 32, FMB_FE_BC_ROOT_SEGMENT, 1.0, 5);
  fmb_fe_modes *all = fe_test_wing(0, 8, 32, FMB_FE_BC_ROOT_SEGMENT, 2.33, 5);
  fmb_fe_modes *pt = fe_test_wing(0, 8, 32, FMB_FE_BC_POINT, 0, 5);
  CHECK(full && seg && all && pt);
  if (full && seg && all && pt) {
    for (int i = 0; i < 5; i++) {
      printf("mode %d: root-clamped %.4f, segment 1.0 m %.4f, point %.4f Hz\n", i + 1,
             full->freq_hz[i], seg->freq_hz[i], pt->freq_hz[i]);
      CHECK(all->freq_hz[i] == full->freq_hz[i]);
    }
    CHECK(pt->freq_hz[0] < seg->freq_hz[0] && seg->freq_hz[0] < full->freq_hz[0]);
    CHECK(pt->freq_hz[2] < seg->freq_hz[2] && seg->freq_hz[2] < full->freq_hz[2]);
    CHECK(seg->type[0] == FMB_FE_MODE_BENDING && pt->type[0] == FMB_FE_MODE_BENDING);
  }
  fmb_fe_modes_free(full);
  fmb_fe_modes_free(seg);
  fmb_fe_modes_free(all);
  fmb_fe_modes_free(pt);
}

static void test_bad_input(void) {
  fmb_fe_plate p;
  fmb_fe_plate_default(&p);
  fmb_error err;
  memset(&err, 0, sizeof err);
  fmb_fe_modes *r = NULL;
  CHECK(fmb_fe_solve(&p, NULL, &r, &err) == FMB_ERR_INPUT && r == NULL);
  CHECK(strcmp(err.where, "length") == 0);
  p.length = 8.88, p.width = 2.33, p.thickness = 0.025, p.density = 30, p.youngs = 8e9;
  p.nx = 8, p.nz = 32;
  p.poisson = 0.5;
  CHECK(fmb_fe_solve(&p, NULL, &r, &err) == FMB_ERR_INPUT);
  CHECK(strcmp(err.where, "poisson") == 0);
  p.poisson = 0.3;
  p.bc = FMB_FE_BC_ROOT_SEGMENT;
  p.segment_width = 0.1; /* narrower than one element: one root node */
  CHECK(fmb_fe_solve(&p, NULL, &r, &err) == FMB_ERR_INPUT);
  p.bc = FMB_FE_BC_POINT;
  p.nx = 7; /* no node on x = 0 */
  CHECK(fmb_fe_solve(&p, NULL, &r, &err) == FMB_ERR_INPUT);
  /* a free plate needs a shift below zero (K is singular) */
  p.bc = FMB_FE_BC_FREE;
  p.nx = 8;
  fmb_fe_options o;
  fmb_fe_options_default(&o);
  o.shift = 0.0;
  CHECK(fmb_fe_solve(&p, &o, &r, &err) == FMB_ERR_INPUT && r == NULL);
  /* a shift above the first eigenvalue: K - sigma M indefinite, a numerical failure */
  p.bc = FMB_FE_BC_ROOT_CLAMPED;
  o.shift = 1e6;
  CHECK(fmb_fe_solve(&p, &o, &r, &err) == FMB_ERR_NUMERIC && r == NULL);
  p.bc = FMB_FE_BC_FREE;
  o.shift = NAN;
  o.n_modes = 100000; /* more than the mesh holds */
  CHECK(fmb_fe_solve(&p, &o, &r, &err) == FMB_ERR_INPUT);
}

int main(void) {
  RUN_CASE(test_free_square());
  RUN_CASE(test_free_wing());
  RUN_CASE(test_clamps());
  RUN_CASE(test_bad_input());
  TEST_MAIN_END();
}
