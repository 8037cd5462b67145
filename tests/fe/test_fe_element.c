/* The plate tool's element, fe_shell4 (src/fe/fe_shell.c over fe_quad4.c) on an a x b
 * rectangle in the plate's x-z plane: rigid-body null spaces and exact energies of the
 * constant-strain, pure-bending and twist patches (docs/fe_modal.md §1). In that plane the
 * shell's membrane (u_x, u_z) and plate (u_y, theta_x, theta_z) parts are uncoupled; without
 * drilling stiffness they are the QM6 and MITC4 matrices, taken from it below. */
#include <math.h>

#include "fe/fe_elem3d.h"
#include "testutil.h"

/* fe_shell4 without drilling stiffness on the rectangle, corners (-,-), (+,-), (+,+), (-,+) in
 * (x, z): the rows and columns of the DOFs dofs[nd] of each corner */
static void rectangle_block(double a, double b, double E, double nu, double c, double kappa, int nd,
                            const int *dofs, double *K) {
  double X[4][3] = {{-a / 2, 0, -b / 2}, {a / 2, 0, -b / 2}, {a / 2, 0, b / 2}, {-a / 2, 0, b / 2}};
  fe_material m = {E, nu, 1.0, kappa};
  double K24[24 * 24];
  if (fe_shell4_stiffness_drill((const double(*)[3])X, c, &m, 0.0, K24) != 0)
    for (int i = 0; i < 24 * 24; i++)
      K24[i] = NAN;
  for (int i = 0; i < 4 * nd; i++)
    for (int j = 0; j < 4 * nd; j++)
      K[i * 4 * nd + j] = K24[(6 * (i / nd) + dofs[i % nd]) * 24 + 6 * (j / nd) + dofs[j % nd]];
}

/* Membrane, DOFs [u_x1, u_z1, ..., u_x4, u_z4] */
static void fe_membrane_stiffness(double a, double b, double E, double nu, double c,
                                  double K[8][8]) {
  static const int d[2] = {FE6_UX, FE6_UZ};
  rectangle_block(a, b, E, nu, c, 5.0 / 6.0, 2, d, &K[0][0]);
}

/* Plate, DOFs [w1, theta_x1, theta_z1, ..., w4, theta_x4, theta_z4] */
static void fe_plate_stiffness(double a, double b, double E, double nu, double c, double kappa,
                               double K[12][12]) {
  static const int d[3] = {FE6_UY, FE6_RX, FE6_RZ};
  rectangle_block(a, b, E, nu, c, kappa, 3, d, &K[0][0]);
}

static const double a = 0.7, b = 0.4, E = 7e10, nu = 0.3, c = 0.01, kappa = 5.0 / 6.0;
static const double ex[4] = {-0.35, 0.35, 0.35, -0.35}, ez[4] = {-0.2, -0.2, 0.2, 0.2};

static double quad(int n, const double *K, const double *u) {
  double s = 0.0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      s += u[i] * K[i * n + j] * u[j];
  return 0.5 * s;
}

static double max_abs_ku(int n, const double *K, const double *u) {
  double worst = 0.0;
  for (int i = 0; i < n; i++) {
    double s = 0.0;
    for (int j = 0; j < n; j++)
      s += K[i * n + j] * u[j];
    worst = fmax(worst, fabs(s));
  }
  return worst;
}

static void test_membrane(void) {
  double K[8][8], u[8];
  fe_membrane_stiffness(a, b, E, nu, c, K);
  double kmax = 0.0;
  for (int i = 0; i < 8; i++)
    for (int j = 0; j < 8; j++) {
      kmax = fmax(kmax, fabs(K[i][j]));
      CHECK_NEAR(K[i][j], K[j][i], 1e-9 * fabs(K[i][i]));
    }
  /* rigid motions: two translations and the in-plane rotation u = omega_y (z, -x) */
  for (int mode = 0; mode < 3; mode++) {
    for (int i = 0; i < 4; i++) {
      u[2 * i] = mode == 0 ? 1.0 : mode == 1 ? 0.0 : ez[i];
      u[2 * i + 1] = mode == 0 ? 0.0 : mode == 1 ? 1.0 : -ex[i];
    }
    CHECK(max_abs_ku(8, &K[0][0], u) < 1e-12 * kmax);
  }
  /* constant strain eps_xx = 1e-3: energy E c/(1-nu^2) eps^2/2 area */
  for (int i = 0; i < 4; i++)
    u[2 * i] = 1e-3 * ex[i], u[2 * i + 1] = 0.0;
  double exact = 0.5 * E * c / (1 - nu * nu) * 1e-6 * a * b;
  CHECK_NEAR(quad(8, &K[0][0], u), exact, 1e-12 * exact);
  /* pure in-plane bending (plane stress): u_z = -k x z, u_x = k (z^2 + nu x^2)/2 gives
   * sigma_zz = -E k x only; QM6 represents it exactly on a rectangle (no parasitic shear) */
  double k = 1e-3;
  for (int i = 0; i < 4; i++) {
    u[2 * i] = 0.5 * k * (ez[i] * ez[i] + nu * ex[i] * ex[i]);
    u[2 * i + 1] = -k * ex[i] * ez[i];
  }
  exact = 0.5 * E * k * k * c * b * (a * a * a / 12.0);
  CHECK_NEAR(quad(8, &K[0][0], u), exact, 1e-10 * exact);
}

static void test_plate(void) {
  double K[12][12], u[12];
  fe_plate_stiffness(a, b, E, nu, c, kappa, K);
  double kmax = 0.0, D = E * c * c * c / (12 * (1 - nu * nu));
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) {
      kmax = fmax(kmax, fabs(K[i][j]));
      CHECK_NEAR(K[i][j], K[j][i], 1e-9 * fabs(K[i][i]));
    }
  /* rigid motions: w = 1; rotation about x (w = -z, theta_x = 1); about z (w = x, theta_z = 1) */
  for (int mode = 0; mode < 3; mode++) {
    for (int i = 0; i < 4; i++) {
      u[3 * i] = mode == 0 ? 1.0 : mode == 1 ? -ez[i] : ex[i];
      u[3 * i + 1] = mode == 1 ? 1.0 : 0.0;
      u[3 * i + 2] = mode == 2 ? 1.0 : 0.0;
    }
    CHECK(max_abs_ku(12, &K[0][0], u) < 1e-12 * kmax);
  }
  /* cylindrical bending w = x^2/2 (theta_z = x, theta_x = 0): energy D/2 area, no shear */
  for (int i = 0; i < 4; i++)
    u[3 * i] = 0.5 * ex[i] * ex[i], u[3 * i + 1] = 0.0, u[3 * i + 2] = ex[i];
  double exact = 0.5 * D * a * b;
  CHECK_NEAR(quad(12, &K[0][0], u), exact, 1e-10 * exact);
  /* the same along z: w = z^2/2, theta_x = -z */
  for (int i = 0; i < 4; i++)
    u[3 * i] = 0.5 * ez[i] * ez[i], u[3 * i + 1] = -ez[i], u[3 * i + 2] = 0.0;
  CHECK_NEAR(quad(12, &K[0][0], u), exact, 1e-10 * exact);
  /* twist w = x z (theta_z = z, theta_x = -x): kappa_xz = -2, energy D (1 - nu) area */
  for (int i = 0; i < 4; i++)
    u[3 * i] = ex[i] * ez[i], u[3 * i + 1] = -ex[i], u[3 * i + 2] = ez[i];
  exact = D * (1 - nu) * a * b;
  CHECK_NEAR(quad(12, &K[0][0], u), exact, 1e-10 * exact);
  /* a thin element stays free of shear locking: its bending energy does not grow as
   * c -> 0 relative to D (MITC4 tying), checked on the cylindrical patch */
  double Kt[12][12];
  double ct = 1e-5, Dt = E * ct * ct * ct / (12 * (1 - nu * nu));
  fe_plate_stiffness(a, b, E, nu, ct, kappa, Kt);
  for (int i = 0; i < 4; i++)
    u[3 * i] = 0.5 * ex[i] * ex[i], u[3 * i + 1] = 0.0, u[3 * i + 2] = ex[i];
  CHECK_NEAR(quad(12, &Kt[0][0], u), 0.5 * Dt * a * b, 1e-6 * 0.5 * Dt * a * b);
}

int main(void) {
  RUN_CASE(test_membrane());
  RUN_CASE(test_plate());
  TEST_MAIN_END();
}
