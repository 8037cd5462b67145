/* The 3-D element library (src/fe/fe_shell.c, fe_quad4.c, fe_tri3.c, fe_beam.c, fe_spring.c;
 * docs/fe_modal.md §10): element null spaces and invariance, patch tests, beams against
 * Euler-Bernoulli and Timoshenko theory, shells against the plate tool and Leissa. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe_dense.h"
#include "fe_test.h"

static unsigned long long rng_state = 20240611ull;
static double urand(void) { /* uniform in [-1, 1) */
  rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(rng_state >> 11) / 4503599627370496.0 - 1.0;
}

/* A random rotation matrix (from a random unit quaternion). */
static void random_rotation(double Q[3][3]) {
  double q[4], n = 0.0;
  for (int k = 0; k < 4; k++)
    q[k] = urand(), n += q[k] * q[k];
  n = sqrt(n);
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                    {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                    {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  memcpy(Q, R, sizeof R);
}

static void rotate(const double Q[3][3], const double a[3], double b[3]) {
  for (int p = 0; p < 3; p++)
    b[p] = Q[p][0] * a[0] + Q[p][1] * a[1] + Q[p][2] * a[2];
}

static double max_abs(int n, const double *a) {
  double m = 0.0;
  for (int i = 0; i < n; i++)
    m = fmax(m, fabs(a[i]));
  return m;
}

static const fe_material steel = {2.1e11, 0.3, 7850.0, 5.0 / 6.0};

/* Symmetric, positive semi-definite, exactly six zero eigenvalues, and the six rigid motions
 * (u = omega x (X - X_0), theta = omega; translations) in its null space. */
static void check_element(const char *name, int nn, const double (*X)[3], const double *K) {
  int n = 6 * nn;
  double kmax = max_abs(n * n, K), w[24], L = 0.0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      CHECK(fabs(K[i * n + j] - K[j * n + i]) <= 1e-14 * kmax);
  CHECK(fe_dense_sym_eigenvalues(n, K, w) == 0);
  int zeros = 0;
  for (int i = 0; i < n; i++)
    zeros += fabs(w[i]) <= 1e-12 * w[n - 1];
  printf("%s: %d zero eigenvalues (|w| <= 1e-12 w_max), lowest %.1e, next %.2e w_max\n", name,
         zeros, w[0] / w[n - 1], w[6] / w[n - 1]);
  CHECK(zeros == 6);
  CHECK(w[0] >= -1e-12 * w[n - 1]);
  CHECK(w[6] > 1e-10 * w[n - 1]);
  for (int a = 1; a < nn; a++)
    for (int k = 0; k < 3; k++)
      L = fmax(L, fabs(X[a][k] - X[0][k]));
  for (int mode = 0; mode < 6; mode++) {
    double u[24] = {0}, Ku[24] = {0}, om[3] = {0};
    for (int a = 0; a < nn; a++) {
      if (mode < 3)
        u[6 * a + mode] = 1.0;
      else {
        om[mode - 3] = 1.0;
        double r[3] = {X[a][0] - X[0][0], X[a][1] - X[0][1], X[a][2] - X[0][2]};
        u[6 * a + 0] = om[1] * r[2] - om[2] * r[1];
        u[6 * a + 1] = om[2] * r[0] - om[0] * r[2];
        u[6 * a + 2] = om[0] * r[1] - om[1] * r[0];
        u[6 * a + mode] = 1.0;
      }
    }
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++)
        Ku[i] += K[i * n + j] * u[j];
    CHECK(max_abs(n, Ku) <= 1e-11 * kmax * fmax(1.0, L));
  }
}

/* An irregular quadrilateral (and its two triangles) in a random plane; h: warp height. */
static void sample_quad(double h, double X[4][3]) {
  const double x[4][2] = {{0.0, 0.0}, {1.1, 0.1}, {1.3, 0.9}, {0.2, 0.7}};
  double Q[3][3];
  random_rotation(Q);
  for (int i = 0; i < 4; i++) {
    double p[3] = {x[i][0], x[i][1], (i % 2 ? -h : h)};
    rotate(Q, p, X[i]);
    X[i][0] += 0.3, X[i][1] -= 0.2, X[i][2] += 0.5;
  }
}

static void test_element_null_spaces(void) {
  double X[4][3], K[24 * 24];
  sample_quad(0.0, X);
  CHECK(fe_shell4_stiffness((const double(*)[3])X, 0.05, &steel, K) == 0);
  check_element("shell4 flat", 4, (const double(*)[3])X, K);
  sample_quad(0.03, X); /* warp 0.03 / sqrt(0.795) = 0.034: projected, rigid links */
  CHECK(fe_shell4_stiffness((const double(*)[3])X, 0.05, &steel, K) == 0);
  check_element("shell4 warped", 4, (const double(*)[3])X, K);
  CHECK(fe_shell3_stiffness((const double(*)[3])X, 0.05, &steel, K) == 0);
  check_element("shell3", 3, (const double(*)[3])X, K);
  fe_beam_section s = {2e-4, 1.5e-8, 4e-8, 3e-8, {0.3, 1.0, -0.2}};
  fe_material tim = steel, eb = steel;
  eb.shear_factor = 0.0;
  double Xb[2][3] = {{0.1, 0.2, 0.3}, {0.5, -0.4, 1.1}};
  CHECK(fe_beam_stiffness((const double(*)[3])Xb, &s, &eb, K) == 0);
  check_element("beam Euler-Bernoulli", 2, (const double(*)[3])Xb, K);
  CHECK(fe_beam_stiffness((const double(*)[3])Xb, &s, &tim, K) == 0);
  check_element("beam Timoshenko", 2, (const double(*)[3])Xb, K);
  double Q[3][3], Xs[2][3] = {{0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}}; /* zero-length spring */
  const double kt[3] = {1e5, 2e5, 3e5}, kr[3] = {10.0, 20.0, 30.0};
  random_rotation(Q);
  fe_spring_stiffness(kt, kr, (const double *)Q, K);
  check_element("spring", 2, (const double(*)[3])Xs, K);
}

/* K(Q X) = T K(X) T^T, T = blockdiag(Q): worst entry difference over max |K|. */
static double rotation_defect(int n, const double *K, const double *Kr, const double Q[3][3]) {
  double worst = 0.0;
  for (int a = 0; a < n; a += 3)
    for (int b = 0; b < n; b += 3)
      for (int p = 0; p < 3; p++)
        for (int q = 0; q < 3; q++) {
          double s = 0.0;
          for (int k = 0; k < 3; k++)
            for (int l = 0; l < 3; l++)
              s += Q[p][k] * K[(a + k) * n + b + l] * Q[q][l];
          worst = fmax(worst, fabs(s - Kr[(a + p) * n + b + q]));
        }
  return worst / max_abs(n * n, K);
}

static void test_rotation_invariance(void) {
  double X[4][3], XR[4][3], Q[3][3], K[24 * 24], KR[24 * 24];
  sample_quad(0.02, X);
  random_rotation(Q);
  for (int i = 0; i < 4; i++)
    rotate(Q, X[i], XR[i]);
  CHECK(fe_shell4_stiffness((const double(*)[3])X, 0.01, &steel, K) == 0);
  CHECK(fe_shell4_stiffness((const double(*)[3])XR, 0.01, &steel, KR) == 0);
  double d4 = rotation_defect(24, K, KR, (const double(*)[3])Q);
  CHECK(fe_shell3_stiffness((const double(*)[3])X, 0.01, &steel, K) == 0);
  CHECK(fe_shell3_stiffness((const double(*)[3])XR, 0.01, &steel, KR) == 0);
  double d3 = rotation_defect(18, K, KR, (const double(*)[3])Q);
  fe_beam_section s = {2e-4, 1.5e-8, 4e-8, 3e-8, {0.3, 1.0, -0.2}}, sr = s;
  rotate(Q, s.v, sr.v);
  CHECK(fe_beam_stiffness((const double(*)[3])X, &s, &steel, K) == 0);
  CHECK(fe_beam_stiffness((const double(*)[3])XR, &sr, &steel, KR) == 0);
  double db = rotation_defect(12, K, KR, (const double(*)[3])Q);
  double Rs[3][3], QRs[3][3];
  const double kt[3] = {1e5, 2e5, 3e5}, kr[3] = {10.0, 20.0, 30.0};
  random_rotation(Rs);
  for (int p = 0; p < 3; p++)
    for (int q = 0; q < 3; q++)
      QRs[p][q] = Q[p][0] * Rs[0][q] + Q[p][1] * Rs[1][q] + Q[p][2] * Rs[2][q];
  fe_spring_stiffness(kt, kr, (const double *)Rs, K);
  fe_spring_stiffness(kt, kr, (const double *)QRs, KR);
  double dsp = rotation_defect(12, K, KR, (const double(*)[3])Q);
  printf("rotation invariance |K(QX) - T K T^T| / max|K|: shell4 %.1e, shell3 %.1e, beam %.1e, "
         "spring %.1e\n",
         d4, d3, db, dsp);
  CHECK(d4 < 1e-13 && d3 < 1e-13 && db < 1e-13 && dsp < 1e-13);
}

static void test_shell_refusals(void) {
  double X[4][3], K[24 * 24];
  sample_quad(0.044, X); /* warp 0.044 / sqrt(0.795) = 0.0493: accepted */
  CHECK(fe_shell4_stiffness((const double(*)[3])X, 0.01, &steel, K) == 0);
  sample_quad(0.046, X); /* 0.0516: refused */
  CHECK(fe_shell4_stiffness((const double(*)[3])X, 0.01, &steel, K) == -1);
  double concave[4][3] = {{0, 0, 0}, {1, 0, 0}, {0.3, 0.3, 0}, {0, 1, 0}};
  CHECK(fe_shell4_stiffness((const double(*)[3])concave, 0.01, &steel, K) == -1);
  double line[3][3] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  CHECK(fe_shell3_stiffness((const double(*)[3])line, 0.01, &steel, K) == -1);
  double sq[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  CHECK(fe_shell4_stiffness((const double(*)[3])sq, 0.0, &steel, K) == -1);
  double Xb[2][3] = {{0, 0, 0}, {0, 0, 1}};
  fe_beam_section s = {2e-4, 1.5e-8, 4e-8, 3e-8, {0.0, 0.0, 2.0}}; /* v along the axis */
  CHECK(fe_beam_stiffness((const double(*)[3])Xb, &s, &steel, K) == -1);
}

/* A flat a x b rectangle in the plate tool's x-z plane: fe_shell4 with its drilling rotations
 * theta_y condensed out (a single element's drilling energy then vanishes) is the membrane
 * (u_x, u_z) plus plate (u_y, theta_x, theta_z) matrix without drilling stiffness, uncoupled. */
static void test_rectangle_drilling_condenses(void) {
  double a = 0.7, b = 0.4, t = 0.01;
  fe_material m = {7e10, 0.3, 2700.0, 5.0 / 6.0};
  double X[4][3] = {{-a / 2, 0, -b / 2}, {a / 2, 0, -b / 2}, {a / 2, 0, b / 2}, {-a / 2, 0, b / 2}};
  double K[24 * 24], Kref[24 * 24];
  CHECK(fe_shell4_stiffness((const double(*)[3])X, t, &m, K) == 0);
  CHECK(fe_shell4_stiffness_drill((const double(*)[3])X, t, &m, 0.0, Kref) == 0);
  /* uncoupled: no membrane-plate entry */
  int coupled = 0;
  for (int i = 0; i < 24; i++)
    for (int j = 0; j < 24; j++) {
      int mi = i % 6 == FE6_UX || i % 6 == FE6_UZ, mj = j % 6 == FE6_UX || j % 6 == FE6_UZ;
      int pi = i % 6 == FE6_UY || i % 6 == FE6_RX || i % 6 == FE6_RZ;
      int pj = j % 6 == FE6_UY || j % 6 == FE6_RX || j % 6 == FE6_RZ;
      coupled |= ((mi && pj) || (pi && mj)) && Kref[i * 24 + j] != 0.0;
    }
  CHECK(!coupled);
  /* condense the four theta_y: K_mm - K_md K_dd^-1 K_dm through the dense helper */
  fe_dense d;
  CHECK(fe_dense_init(&d, 4) == 0);
  int nodes[4] = {0, 1, 2, 3}, im[20], ir[4], nm = 0, nr = 0;
  fe_dense_add(&d, 4, nodes, K);
  for (int i = 0; i < 24; i++) {
    if (i % 6 == FE6_RY)
      ir[nr++] = i;
    else
      im[nm++] = i;
  }
  double Kc[20 * 20], worst = 0.0, kmax = 0.0;
  CHECK(fe_dense_condense(&d, im, nm, ir, nr, Kc) == 0);
  for (int p = 0; p < nm; p++)
    for (int q = 0; q < nm; q++) {
      worst = fmax(worst, fabs(Kc[p * nm + q] - Kref[im[p] * 24 + im[q]]));
      kmax = fmax(kmax, fabs(Kref[im[p] * 24 + im[q]]));
    }
  printf("rectangle: fe_shell4 (theta_y condensed) vs without drilling: %.1e of max |K|\n",
         worst / kmax);
  CHECK(worst <= 1e-12 * kmax);
  fe_dense_free(&d);
}

/* The exact constant-strain, constant-curvature field at local point p of the plane
 * (origin o, rows Q^T: e1, e2, n = columns of Q): u = (A p, w), theta = (w,2, -w,1, omega)
 * with w = (k11 x^2 + 2 k12 x y + k22 y^2)/2 and omega = (A21 - A12)/2 (fe_shell_local.h). */
static void patch_field(const double Q[3][3], const double p[2], double u[6]) {
  const double A[2][2] = {{1e-3, 2e-3}, {-0.5e-3, 1.5e-3}}, k11 = 0.02, k12 = -0.01, k22 = 0.03;
  double x = p[0], y = p[1], w = 0.5 * (k11 * x * x + 2 * k12 * x * y + k22 * y * y);
  double ul[3] = {A[0][0] * x + A[0][1] * y, A[1][0] * x + A[1][1] * y, w};
  double tl[3] = {k12 * x + k22 * y, -(k11 * x + k12 * y), 0.5 * (A[1][0] - A[0][1])};
  rotate(Q, ul, u);
  rotate(Q, tl, u + 3);
}

/* MacNeal-Harder patch (0.24 x 0.12, four interior nodes) of quads or of triangles in a
 * random plane: boundary nodes take the exact field, the interior nodes must reproduce it. */
static void test_patch(int triangles) {
  const double p[8][2] = {{0, 0},       {0.24, 0},    {0.24, 0.12}, {0, 0.12},
                          {0.04, 0.02}, {0.18, 0.03}, {0.16, 0.08}, {0.08, 0.08}};
  const int quads[5][4] = {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};
  double Q[3][3], X[8][3], K[24 * 24];
  random_rotation(Q);
  for (int i = 0; i < 8; i++) {
    double pl[3] = {p[i][0], p[i][1], 0.0};
    rotate(Q, pl, X[i]);
  }
  fe_dense d;
  CHECK(fe_dense_init(&d, 8) == 0);
  for (int e = 0; e < 5; e++) {
    const int *q = quads[e];
    if (!triangles) {
      double Xe[4][3];
      for (int i = 0; i < 4; i++)
        memcpy(Xe[i], X[q[i]], sizeof Xe[i]);
      CHECK(fe_shell4_stiffness((const double(*)[3])Xe, 0.02, &steel, K) == 0);
      fe_dense_add(&d, 4, q, K);
      continue;
    }
    for (int h = 0; h < 2; h++) { /* split along corner 0 - corner 2 */
      int tn[3] = {q[0], q[1 + h], q[2 + h]};
      double Xe[3][3];
      for (int i = 0; i < 3; i++)
        memcpy(Xe[i], X[tn[i]], sizeof Xe[i]);
      CHECK(fe_shell3_stiffness((const double(*)[3])Xe, 0.02, &steel, K) == 0);
      fe_dense_add(&d, 3, tn, K);
    }
  }
  /* K_ii u_i = -K_ib u_b over the 24 interior DOFs (nodes 4-7 = DOFs 24-47) */
  double ub[24], ue[24], A[24 * 24], rhs[24], worst = 0.0, umax = 0.0;
  for (int i = 0; i < 4; i++) {
    patch_field((const double(*)[3])Q, p[i], ub + 6 * i);
    patch_field((const double(*)[3])Q, p[4 + i], ue + 6 * i);
  }
  for (int r = 0; r < 24; r++) {
    rhs[r] = 0.0;
    for (int c = 0; c < 24; c++) {
      A[r + 24 * c] = d.K[(24 + r) * d.n + 24 + c];
      rhs[r] -= d.K[(24 + r) * d.n + c] * ub[c];
    }
  }
  int n = 24, one = 1, info = 0;
  dpotrf_("L", &n, A, &n, &info);
  CHECK(info == 0);
  dpotrs_("L", &n, &one, A, &n, rhs, &n, &info);
  for (int r = 0; r < 24; r++) {
    worst = fmax(worst, fabs(rhs[r] - ue[r]));
    umax = fmax(umax, fabs(ue[r]));
  }
  printf("patch test (%s, membrane strain + curvature): interior error %.1e of max |u|\n",
         triangles ? "CST + DKT" : "QM6 + MITC4", worst / umax);
  CHECK(worst <= 1e-9 * umax);
  fe_dense_free(&d);
}

/* Straight beam of n_el elements, length L, along Q e_x with orientation vector Q s0->v
 * (Q NULL: the identity); DOF masks fixed at node 0, at the last node and at every node;
 * rotary inertia lumped when rotary. Returns the number of eigenvalues in lambda. */
static int beam_modes(int n_el, double L, const double (*Q)[3], const fe_beam_section *s0,
                      const fe_material *m, unsigned mask0, unsigned mask1, unsigned mask_all,
                      int rotary, double *lambda) {
  static const double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (!Q)
    Q = I3;
  fe_beam_section s = *s0;
  rotate(Q, s0->v, s.v);
  fe_dense d;
  if (fe_dense_init(&d, n_el + 1))
    return -1;
  for (int e = 0; e < n_el; e++) {
    double X[2][3], K[144], mn, rot[3][3];
    for (int i = 0; i < 2; i++) {
      double p[3] = {L * (e + i) / n_el, 0.0, 0.0};
      rotate(Q, p, X[i]);
    }
    int nodes[2] = {e, e + 1};
    if (fe_beam_stiffness((const double(*)[3])X, &s, m, K) ||
        fe_beam_lumped_mass((const double(*)[3])X, &s, m, &mn, rot))
      return -1;
    fe_dense_add(&d, 2, nodes, K);
    for (int i = 0; i < 2; i++)
      fe_dense_add_mass(&d, nodes[i], mn, rotary ? (const double(*)[3])rot : NULL);
  }
  for (int i = 0; i <= n_el; i++)
    fe_dense_fix(&d, i, mask_all | (i == 0 ? mask0 : 0u) | (i == n_el ? mask1 : 0u));
  int ne = fe_dense_eigen(&d, lambda);
  fe_dense_free(&d);
  return ne;
}

/* beta L of omega for a beam of bending stiffness E I: omega = beta^2 sqrt(E I / (rho A)). */
static double beta_l(double omega2, double L, double EI, double rhoA) {
  return L * sqrt(sqrt(omega2) / sqrt(EI / rhoA));
}

/* A 14.1 x 10 mm steel bar (Iz = 2 Iy): the two bending planes' modes interleave as listed. */
static const double bar_b = 0.014142135623730951, bar_h = 0.01;
static fe_beam_section bar_section(void) {
  fe_beam_section s = {bar_b * bar_h,
                       bar_b * pow(bar_h, 3) / 12,
                       bar_h * pow(bar_b, 3) / 12,
                       0.196 * bar_b * pow(bar_h, 3),
                       {0.0, 1.0, 0.0}};
  return s;
}

static void test_beam_cantilever(void) {
  const double beta[3] = {1.8751040687119611, 4.6940911329741746, 7.8547574382376126};
  fe_beam_section s = bar_section();
  fe_material eb = steel;
  eb.shear_factor = 0.0;
  double L = 1.0, lam[6 * 61], rhoA = steel.density * s.area;
  CHECK(beam_modes(60, L, NULL, &s, &eb, 63u, 0u, 0u, 0, lam) > 6);
  for (int k = 0; k < 6; k++) { /* Iy plane: modes 0, 2, 4; Iz plane (x sqrt 2): 1, 3, 5 */
    double EI = eb.youngs * (k % 2 ? s.iz : s.iy), bl = beta_l(lam[k], L, EI, rhoA);
    printf("cantilever Euler-Bernoulli beam mode %d: beta L %.5f (exact %.5f, %+.3f%%)\n", k + 1,
           bl, beta[k / 2], 100 * (bl / beta[k / 2] - 1));
    CHECK(fabs(bl / beta[k / 2] - 1) < 1e-3);
  }
}

static void test_beam_free_free(void) {
  const double beta[2] = {4.7300407448627040, 7.8532046240958376};
  fe_beam_section s = bar_section();
  fe_material eb = steel;
  eb.shear_factor = 0.0;
  double L = 2.0, lam[6 * 61], lamr[6 * 61], rhoA = steel.density * s.area, Q[3][3];
  CHECK(beam_modes(60, L, NULL, &s, &eb, 0u, 0u, 0u, 1, lam) > 10);
  for (int k = 0; k < 6; k++)
    CHECK(fabs(lam[k]) < 1e-8 * lam[6]);
  for (int k = 6; k < 10; k++) {
    double EI = eb.youngs * (k % 2 ? s.iz : s.iy), bl = beta_l(lam[k], L, EI, rhoA);
    double ref = beta[(k - 6) / 2];
    printf("free-free Euler-Bernoulli beam mode %d: beta L %.5f (exact %.5f, %+.3f%%)\n", k + 1, bl,
           ref, 100 * (bl / ref - 1));
    CHECK(fabs(bl / ref - 1) < 1e-3);
  }
  /* the same beam along a random direction, with a rotated orientation vector */
  random_rotation(Q);
  CHECK(beam_modes(60, L, (const double(*)[3])Q, &s, &eb, 0u, 0u, 0u, 1, lamr) > 10);
  double worst = 0.0;
  for (int k = 0; k < 6; k++)
    CHECK(fabs(lamr[k]) < 1e-8 * lamr[6]);
  for (int k = 6; k < 20; k++)
    worst = fmax(worst, fabs(lamr[k] / lam[k] - 1));
  printf("free-free beam in a random orientation: modes 7-20 within %.1e\n", worst);
  CHECK(worst < 1e-9);
}

/* Hinged-hinged Timoshenko beam: with w = W sin(k x), psi = P cos(k x), k = n pi / L, the
 * equations rho A w_tt = k G A (w'' - psi'), rho I psi_tt = E I psi'' + k G A (w' - psi)
 * give rho A rho I s^2 - (kGA k^2 rho I + (E I k^2 + kGA) rho A) s + kGA E I k^4 = 0,
 * s = omega^2 (Timoshenko 1921; Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935, the
 * hinged-hinged case); the lower root is the bending branch. */
static double timoshenko_hinged(int n, double L, double E, double G, double kappa, double rho,
                                double A, double I) {
  double k = n * fe_test_pi / L, kGA = kappa * G * A;
  double a = rho * A * rho * I, b = kGA * k * k * rho * I + (E * I * k * k + kGA) * rho * A;
  double c = kGA * E * I * pow(k, 4);
  return (b - sqrt(b * b - 4 * a * c)) / (2 * a);
}

static void test_timoshenko_thick_beam(void) {
  /* L / h = 5 square steel beam, bending in the x-y plane only (u_x, u_z, theta_x, theta_y
   * held at every node), u_y = 0 at both ends; rotary inertia lumped */
  double L = 1.0, h = 0.2, lam[6 * 201];
  fe_beam_section s = {h * h, pow(h, 4) / 12, pow(h, 4) / 12, 0.1406 * pow(h, 4), {0, 1, 0}};
  const unsigned planar = 1u << FE6_UX | 1u << FE6_UZ | 1u << FE6_RX | 1u << FE6_RY;
  CHECK(beam_modes(200, L, NULL, &s, &steel, 1u << FE6_UY, 1u << FE6_UY, planar, 1, lam) > 3);
  double G = steel.youngs / (2 * (1 + steel.poisson));
  for (int n = 1; n <= 3; n++) {
    double ref =
        timoshenko_hinged(n, L, steel.youngs, G, steel.shear_factor, steel.density, s.area, s.iz);
    double eb = pow(n * fe_test_pi / L, 4) * steel.youngs * s.iz / (steel.density * s.area);
    double f = sqrt(lam[n - 1] / ref);
    printf("hinged Timoshenko beam L/h = 5 mode %d: omega / theory %.6f (Euler-Bernoulli would "
           "be %+.2f%%)\n",
           n, f, 100 * (sqrt(eb / ref) - 1));
    CHECK(fabs(f - 1) < 1e-3);
    CHECK(sqrt(eb / ref) > 1.03); /* the shear and rotary-inertia effect is in */
  }
}

/* Slender limit: the Timoshenko element's frequencies tend to Euler-Bernoulli's as (h/L)^2. */
static void test_timoshenko_slender_limit(void) {
  double L = 1.0, diff[2];
  for (int c = 0; c < 2; c++) {
    double h = c == 0 ? 0.01 : 0.001, lt[6 * 41], le[6 * 41];
    fe_beam_section s = {h * h, pow(h, 4) / 12, pow(h, 4) / 12, 0.1406 * pow(h, 4), {0, 1, 0}};
    fe_material eb = steel;
    eb.shear_factor = 0.0;
    CHECK(beam_modes(40, L, NULL, &s, &steel, 63u, 0u, 0u, 0, lt) > 6);
    CHECK(beam_modes(40, L, NULL, &s, &eb, 63u, 0u, 0u, 0, le) > 6);
    diff[c] = 0.0;
    for (int k = 0; k < 6; k++)
      diff[c] = fmax(diff[c], fabs(sqrt(lt[k] / le[k]) - 1));
    printf("cantilever L/h = %g: Timoshenko vs Euler-Bernoulli elements, first 6 modes within "
           "%.2e\n",
           L / h, diff[c]);
  }
  CHECK(diff[1] < 2e-5); /* ~ (beta_3 r / L)^2 (1 + E / kG) / 2 = 1.1e-5 */
  CHECK(diff[0] / diff[1] > 50 && diff[0] / diff[1] < 200);
}

/* Shell model: nodes P[n_nodes][3], n_el elements of nn corners (conn[n_el][nn]), DOF mask
 * per node, translational lumped masses; the drilling factor drill. Returns the number of
 * eigenvalues omega^2 in lambda, -1 on failure. */
static int shell_modes(int n_nodes, const double *P, int n_el, int nn, const int *conn, double t,
                       const fe_material *m, double drill, const unsigned *mask, double *lambda,
                       int n_refine) {
  fe_dense d;
  if (fe_dense_init(&d, n_nodes))
    return -1;
  int bad = 0;
  for (int e = 0; e < n_el && !bad; e++) {
    const int *c = conn + nn * e;
    double X[4][3], K[24 * 24], mn, rot[3][3];
    for (int i = 0; i < nn; i++)
      memcpy(X[i], P + 3 * c[i], sizeof X[i]);
    bad = nn == 4 ? fe_shell4_stiffness_drill((const double(*)[3])X, t, m, drill, K)
                  : fe_shell3_stiffness_drill((const double(*)[3])X, t, m, drill, K);
    bad = bad || fe_shell_lumped_mass((const double(*)[3])X, nn, t, m, &mn, rot);
    fe_dense_add(&d, nn, c, K);
    for (int i = 0; i < nn; i++)
      fe_dense_add_mass(&d, c[i], mn, NULL);
  }
  for (int i = 0; i < n_nodes; i++)
    fe_dense_fix(&d, i, mask[i]);
  int ne = bad ? -1 : fe_dense_eigen(&d, lambda);
  for (int k = 0; k < n_refine && k < ne; k++)
    lambda[k] = fe_dense_refine(&d, lambda[k]);
  fe_dense_free(&d);
  return ne;
}

/* Connectivity of an nx x nz grid (node iz (nx + 1) + ix): quads (kind 0) or each quad split
 * in two triangles along its 1-3 (kind 1) or 2-4 diagonal (kind 2). Returns the count. */
static int grid_elements(int nx, int nz, int kind, int *conn) {
  int ne = 0, w = nx + 1;
  for (int iz = 0; iz < nz; iz++)
    for (int ix = 0; ix < nx; ix++) {
      int q[4] = {iz * w + ix, iz * w + ix + 1, (iz + 1) * w + ix + 1, (iz + 1) * w + ix};
      if (kind == 0) {
        memcpy(conn + 4 * ne++, q, sizeof q);
        continue;
      }
      int s = kind == 1 ? 0 : 1; /* first corner of the split diagonal */
      int t1[3] = {q[s], q[s + 1], q[(s + 2) % 4]}, t2[3] = {q[s], q[(s + 2) % 4], q[(s + 3) % 4]};
      memcpy(conn + 3 * ne++, t1, sizeof t1);
      memcpy(conn + 3 * ne++, t2, sizeof t2);
    }
  return ne;
}

static const fe_material wing_mat = {8e9, 0.3, 30.0, 5.0 / 6.0};
static const double wing_t = 0.025;

/* The robot wing (tools/gen_wing_modes.sh) on an nx x nz grid at the plate tool's node
 * positions P (rotated by Q unless NULL), root clamped; the lowest n_modes frequencies. */
static int wing_frequencies(const fmb_fe_modes *r, const double (*Q)[3], int kind, double drill,
                            int n_modes, int refine, double *f_hz) {
  int nx = r->nx, nz = r->nz, nn = r->n_nodes, npe = kind ? 3 : 4;
  double *P = malloc(sizeof(double) * 3 * (size_t)nn),
         *lam = malloc(sizeof(double) * 6 * (size_t)nn);
  int *conn = malloc(sizeof(int) * 6 * (size_t)(nx * nz));
  unsigned *mask = calloc((size_t)nn, sizeof(unsigned));
  for (int i = 0; i < nn; i++) {
    if (Q)
      rotate(Q, r->node_pos + 3 * i, P + 3 * i);
    else
      memcpy(P + 3 * i, r->node_pos + 3 * i, 3 * sizeof(double));
    mask[i] = i <= nx ? 63u : 0u;
  }
  int ne = grid_elements(nx, nz, kind, conn);
  int nl =
      shell_modes(nn, P, ne, npe, conn, wing_t, &wing_mat, drill, mask, lam, refine ? n_modes : 0);
  for (int k = 0; k < n_modes && nl >= n_modes; k++)
    f_hz[k] = sqrt(lam[k]) / (2 * fe_test_pi);
  free(P), free(lam), free(conn), free(mask);
  return nl >= n_modes ? 0 : -1;
}

static void test_wing_matches_plate_tool(void) {
  fmb_fe_modes *r = fe_test_wing(0, 4, 16, FMB_FE_BC_ROOT_CLAMPED, 0, 6);
  CHECK(r != NULL);
  if (!r)
    return;
  double f[6], fr[6], Q[3][3], worst = 0.0, worst_r = 0.0;
  random_rotation(Q);
  CHECK(wing_frequencies(r, NULL, 0, FE_SHELL_DRILL_FACTOR, 6, 1, f) == 0);
  CHECK(wing_frequencies(r, (const double(*)[3])Q, 0, FE_SHELL_DRILL_FACTOR, 6, 1, fr) == 0);
  for (int k = 0; k < 6; k++) {
    worst = fmax(worst, fabs(f[k] / r->freq_hz[k] - 1));
    worst_r = fmax(worst_r, fabs(fr[k] / r->freq_hz[k] - 1));
    printf("robot wing 4x16 mode %d: plate tool %.12f Hz, fe_shell4 %.12f Hz, rotated %.12f Hz\n",
           k + 1, r->freq_hz[k], f[k], fr[k]);
  }
  /* In a random orientation every DOF mixes membrane and bending: rounding of the membrane
   * stiffness k_m = E t / (1 - nu^2) then limits omega^2 to about DBL_EPSILON k_m / m
   * relative to omega^2 m (m the mean node mass), whatever the solver. */
  double m_node = wing_mat.density * wing_t * 8.88 * 2.33 / r->n_nodes;
  double k_m = wing_mat.youngs * wing_t / (1 - wing_mat.poisson * wing_mat.poisson);
  double omega2 = 4 * fe_test_pi * fe_test_pi * r->freq_hz[0] * r->freq_hz[0];
  double floor_r = DBL_EPSILON * k_m / (omega2 * m_node);
  printf("fe_shell4 vs plate tool: %.1e (x-z plane), %.1e (random orientation; rounding floor "
         "%.1e)\n",
         worst, worst_r, floor_r);
  CHECK(worst < 1e-9);
  CHECK(worst_r < fmax(1e-9, floor_r));
  fmb_fe_modes_free(r);
}

/* Triangles (DKT + CST) on the wing, both diagonal directions, against the quads (the plate
 * tool, MITC4 + QM6) on the same grid: the gap closes as the grid is refined. */
static void test_wing_triangles_converge(void) {
  double prev[2] = {1.0, 1.0};
  for (int level = 0; level < 3; level++) {
    int nx = 2 << level, nz = 8 << level;
    fmb_fe_modes *r = fe_test_wing(0, nx, nz, FMB_FE_BC_ROOT_CLAMPED, 0, 5);
    CHECK(r != NULL);
    if (!r)
      return;
    for (int kind = 1; kind <= 2; kind++) {
      double f[5], worst = 0.0;
      CHECK(wing_frequencies(r, NULL, kind, FE_SHELL_DRILL_FACTOR, 5, 0, f) == 0);
      for (int k = 0; k < 5; k++)
        worst = fmax(worst, fabs(f[k] / r->freq_hz[k] - 1));
      printf("robot wing %dx%d, triangles along diagonal %s: modes 1-5 within %.3f%% of the "
             "quads (mode 1 %.5f Hz vs %.5f Hz)\n",
             nx, nz, kind == 1 ? "1-3" : "2-4", 100 * worst, f[0], r->freq_hz[0]);
      CHECK(worst < prev[kind - 1]);
      prev[kind - 1] = worst;
      if (level == 2)
        CHECK(worst < 5e-3);
    }
    fmb_fe_modes_free(r);
  }
}

/* Simply supported square plate, a = 1 m, t = a/100, on an irregular n x n grid (interior
 * nodes moved by up to 0.2 h in x and y): Leissa, Vibration of Plates, NASA SP-160 (1969),
 * eq. 4.21: lambda = omega a^2 sqrt(rho t / D) = pi^2 (i^2 + j^2) = 19.739, 49.348 (twice),
 * 78.957. Hard support: w = 0 and the tangential rotation held on the edges; in-plane
 * displacements held everywhere (the membrane is uncoupled in a flat plate). */
static void test_ss_irregular_plate(int kind) {
  const int n = 16, nn = (n + 1) * (n + 1);
  const double a = 1.0, t = 0.01, pi2 = fe_test_pi * fe_test_pi;
  const double ref[4] = {2 * pi2, 5 * pi2, 5 * pi2, 8 * pi2};
  double P[17 * 17 * 3], lam[6 * 17 * 17];
  unsigned mask[17 * 17];
  int conn[2 * 16 * 16 * 3];
  for (int iy = 0; iy <= n; iy++)
    for (int ix = 0; ix <= n; ix++) {
      int i = iy * (n + 1) + ix, edge_x = ix == 0 || ix == n, edge_y = iy == 0 || iy == n;
      double dx = edge_x ? 0.0 : 0.2 * urand(), dy = edge_y ? 0.0 : 0.2 * urand();
      P[3 * i] = a * (ix + dx) / n, P[3 * i + 1] = a * (iy + dy) / n, P[3 * i + 2] = 0.0;
      mask[i] = 1u << FE6_UX | 1u << FE6_UY;
      if (edge_x || edge_y)
        mask[i] |= 1u << FE6_UZ;
      if (edge_x) /* w,y = theta_x = 0 along x = 0, a */
        mask[i] |= 1u << FE6_RX;
      if (edge_y) /* w,x = -theta_y = 0 along y = 0, a */
        mask[i] |= 1u << FE6_RY;
    }
  int ne = grid_elements(n, n, kind, conn);
  CHECK(shell_modes(nn, P, ne, kind ? 3 : 4, conn, t, &steel, FE_SHELL_DRILL_FACTOR, mask, lam,
                    0) >= 4);
  double D = steel.youngs * t * t * t / (12 * (1 - steel.poisson * steel.poisson));
  for (int k = 0; k < 4; k++) {
    double l = sqrt(lam[k]) * a * a * sqrt(steel.density * t / D);
    printf("simply supported square plate, irregular %dx%d %s, mode %d: lambda %.4f (Leissa %.4f, "
           "%+.2f%%)\n",
           n, n, kind ? "triangles" : "quads", k + 1, l, ref[k], 100 * (l / ref[k] - 1));
    CHECK(fabs(l / ref[k] - 1) < 1e-2);
  }
}

/* An angle section (two 0.3 m flanges at 90 degrees, 3 m long, t = 1 cm, steel), cantilever:
 * at the fold each flange's drilling rotation is the other's bending rotation, the case where
 * the drilling stiffness could matter. Frequencies with ten times and a tenth of the default
 * drilling factor against the default. */
static void test_drilling_independence(void) {
  const int nb = 4, nl = 24, w = 2 * nb + 1, nn = w * (nl + 1);
  double P[9 * 25 * 3], lam[3][6 * 9 * 25];
  unsigned mask[9 * 25];
  int conn[2 * 4 * 24 * 4], ne = 0;
  for (int j = 0; j <= nl; j++)
    for (int c = 0; c < w; c++) { /* column 0: the fold; 1..nb flange x; nb+1..2nb flange y */
      int i = j * w + c, f = c > nb, s = f ? c - nb : c;
      P[3 * i] = f ? 0.0 : 0.3 * s / nb;
      P[3 * i + 1] = f ? 0.3 * s / nb : 0.0;
      P[3 * i + 2] = 3.0 * j / nl;
      mask[i] = j == 0 ? 63u : 0u;
    }
  for (int j = 0; j < nl; j++)
    for (int f = 0; f < 2; f++)
      for (int s = 0; s < nb; s++) {
        int c0 = s == 0 ? 0 : f * nb + s, c1 = f * nb + s + 1;
        int q[4] = {j * w + c0, j * w + c1, (j + 1) * w + c1, (j + 1) * w + c0};
        memcpy(conn + 4 * ne++, q, sizeof q);
      }
  const double factor[3] = {FE_SHELL_DRILL_FACTOR, 10 * FE_SHELL_DRILL_FACTOR,
                            0.1 * FE_SHELL_DRILL_FACTOR};
  for (int v = 0; v < 3; v++)
    CHECK(shell_modes(nn, P, ne, 4, conn, 0.01, &steel, factor[v], mask, lam[v], 0) >= 8);
  for (int v = 1; v < 3; v++) {
    double worst = 0.0;
    for (int k = 0; k < 8; k++)
      worst = fmax(worst, fabs(sqrt(lam[v][k] / lam[0][k]) - 1));
    printf("angle section, drilling factor %g vs %g: first 8 frequencies within %.1e (mode 1 "
           "%.4f Hz)\n",
           factor[v], factor[0], worst, sqrt(lam[0][0]) / (2 * fe_test_pi));
    CHECK(worst < 1e-6);
  }
}

int main(void) {
  RUN_CASE(test_element_null_spaces());
  RUN_CASE(test_rotation_invariance());
  RUN_CASE(test_shell_refusals());
  RUN_CASE(test_rectangle_drilling_condenses());
  RUN_CASE(test_patch(0));
  RUN_CASE(test_patch(1));
  RUN_CASE(test_beam_cantilever());
  RUN_CASE(test_beam_free_free());
  RUN_CASE(test_timoshenko_thick_beam());
  RUN_CASE(test_timoshenko_slender_limit());
  RUN_CASE(test_wing_matches_plate_tool());
  RUN_CASE(test_wing_triangles_converge());
  RUN_CASE(test_ss_irregular_plate(0));
  RUN_CASE(test_ss_irregular_plate(1));
  RUN_CASE(test_drilling_independence());
  TEST_MAIN_END();
}
