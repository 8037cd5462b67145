/* Element geometric stiffness and the straight beam's modal data (src/fe/fe_geometric.c,
 * fe_beam_modal.c): rigid motions, the work of the prestress on a rotation, the beam's
 * frequencies and Southwell coefficient against the exact values, the load cases' signs. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fe/fe_geometric.h"
#include "flexmb/fe.h"
#include "flexmb/files.h"
#include "testutil.h"

/* u^T K u / 2 of a 12- or 24-DOF vector */
static double energy(const double *K, const double *u, int n) {
  double e = 0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      e += 0.5 * u[i] * K[i * n + j] * u[j];
  return e;
}

/* A beam of length 2 along (1, 1, 0)/sqrt 2 under N = 3: a translation does no work, a small
 * rotation theta about an axis normal to the beam stores N L theta^2 / 2 (the shortening of
 * the chord L (1 - cos theta) times N), about the axis none. */
static void test_beam_element(void) {
  const double X[2][3] = {{0, 0, 0}, {sqrt(2.0), sqrt(2.0), 0}}, v[3] = {0, 0, 1};
  double KG[144], u[12];
  CHECK(fe_beam_geometric_stiffness(X, v, 3.0, 0.0, KG) == 0);
  for (int i = 0; i < 144; i++)
    CHECK(fabs(KG[i] - KG[(i % 12) * 12 + i / 12]) < 1e-12);
  memset(u, 0, sizeof u);
  for (int a = 0; a < 2; a++)
    u[6 * a] = 0.3, u[6 * a + 1] = -0.2, u[6 * a + 2] = 0.5;
  CHECK(fabs(energy(KG, u, 12)) < 1e-12);
  /* rotation theta about z at node 0: node 1 moves theta e_z x (X1 - X0), both turn theta */
  double th = 1e-3;
  memset(u, 0, sizeof u);
  u[6] = -th * X[1][1], u[7] = th * X[1][0], u[5] = u[11] = th;
  CHECK_NEAR(energy(KG, u, 12), 0.5 * 3.0 * 2.0 * th * th, 1e-12);
  memset(u, 0, sizeof u); /* about the beam's own axis: no work (ip_a = 0) */
  u[3] = u[9] = th / sqrt(2.0), u[4] = u[10] = th / sqrt(2.0);
  CHECK(fabs(energy(KG, u, 12)) < 1e-15);
  const double Xs[2][3] = {{0, 0, 0}, {1, 0, 0}};
  double ue[12] = {0};
  ue[6] = 2e-3;
  CHECK_NEAR(fe_beam_axial_force(Xs, 5e4, ue), 100.0, 1e-9);
}

/* A 2 x 1 quadrilateral (and a triangle) under N_11 = 4, N_22 = 1, N_12 = 0.5: a translation
 * does no work, a linear field u_z = g . x stores area g^T N g / 2. */
static void test_shell_element(void) {
  const double Q[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  const double Tr[3][3] = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  const double n[3] = {4, 1, 0.5}, g[2] = {0.3, -0.7};
  double KG[576], u[24];
  for (int shape = 0; shape < 2; shape++) {
    int nodes = shape ? 3 : 4;
    const double(*X)[3] = shape ? Tr : Q;
    double area = shape ? 1.0 : 2.0;
    CHECK(fe_shell_geometric_stiffness(X, nodes, n, KG) == 0);
    memset(u, 0, sizeof u);
    for (int a = 0; a < nodes; a++)
      u[6 * a + 2] = 1.0;
    CHECK(fabs(energy(KG, u, 6 * nodes)) < 1e-12);
    for (int a = 0; a < nodes; a++)
      u[6 * a + 2] = g[0] * X[a][0] + g[1] * X[a][1];
    double want =
        0.5 * area * (g[0] * (n[0] * g[0] + n[2] * g[1]) + g[1] * (n[2] * g[0] + n[1] * g[1]));
    CHECK_NEAR(energy(KG, u, 6 * nodes), want, 1e-12);
  }
}

/* The Kane-Ryan-Banerjee beam: frequencies within 0.2 % of Euler-Bernoulli's, the first
 * centrifugal coefficient within 1e-3 of Southwell's 1.1932, the y and z planes equal and
 * uncoupled, an axial acceleration towards the tip compressive (negative), no stiffness from
 * an angular acceleration about the spin axis (it bends, it does not stretch). */
static void test_beam_modal(void) {
  fmb_fe_beam b;
  fmb_fe_beam_default(&b);
  b.length = 10, b.mass_per_length = 1.2, b.ei_z = b.ei_y = 14000, b.ea = 2.8e7, b.gj = 14000;
  b.n_attach = 1, b.attach_x[0] = 10;
  fmb_modal *md = NULL;
  fmb_error err;
  CHECK(fmb_fe_beam_modal(&b, &md, &err) == FMB_OK);
  if (!md)
    return;
  const double beta[4] = {3.5160152, 22.0344916, 61.6972144, 120.901916};
  double wref = sqrt(14000.0 / (1.2 * 1e4)), s = md->n_modes;
  for (int i = 0; i < 8; i++)
    CHECK(fabs(2 * M_PI * md->freq_hz[i] / (beta[i / 2] * wref) - 1) < 2e-3);
  CHECK(md->n_kg == 15);
  const double *Kzz = md->kg + 2 * 64, *Kyy = md->kg + 1 * 64, *Kax = md->kg + 9 * 64,
               *Kaz = md->kg + 8 * 64;
  printf("Southwell coefficient of mode 1: %.5f (exact 1.1932); axial accel %.5f\n", Kzz[0],
         Kax[0]);
  CHECK(fabs(Kzz[0] - 1.1932) < 1e-3);
  CHECK(fabs(Kzz[0] - Kyy[0]) < 1e-12 && fabs(Kzz[1]) < 1e-12);
  CHECK(Kax[0] < 0);
  for (int i = 0; i < 64; i++)
    CHECK(fabs(Kaz[i]) < 1e-12);
  /* a unit force along x at the tip: tension N = 1 over the whole beam, K_11 = int phi'^2 */
  const double *Kfx = md->kg + 12 * 64;
  CHECK(Kfx[0] > 0);
  (void)s;
  fmb_modal_free(md);
}

int main(void) {
  RUN_CASE(test_beam_element());
  RUN_CASE(test_shell_element());
  RUN_CASE(test_beam_modal());
  TEST_MAIN_END();
}
