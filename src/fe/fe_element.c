/* The rectangular plate element (docs/fe_modal.md §1): fe_quad4.c's QM6 membrane and MITC4
 * plate on an a x b rectangle, with its exact gradients 2/a, 2/b (the general element's
 * J^-1 gives the same matrices to rounding, not to the bit, and the shipped wing files keep
 * these bits); the B^T D B sums and the condensation are fe_quad4.c's.
 *
 * Plate coordinates: mid-surface y = 0, in-plane axes x (width) and z (length), normal y.
 * With rotation vector theta = (theta_x, ., theta_z), a point at height y moves by
 * u = u0 + theta x (y e_y), so u_x = u0_x - y theta_z and u_z = u0_z + y theta_x; in the
 * Kirchhoff limit theta_z = dw/dx and theta_x = -dw/dz.
 *
 * Natural coordinates (xi, eta) in [-1, 1]^2 with x = x_c + xi a/2, z = z_c + eta b/2;
 * element nodes 1 (-1,-1), 2 (1,-1), 3 (1,1), 4 (-1,1).
 */
#include <math.h>
#include <string.h>

#include "fe_element.h"
#include "fe_shell_local.h"

static const double node_xi[4] = {-1.0, 1.0, 1.0, -1.0};
static const double node_eta[4] = {-1.0, -1.0, 1.0, 1.0};

/* Bilinear shape-function derivatives with respect to x and z at (xi, eta). */
static void shape_derivatives(double a, double b, double xi, double eta, double dNdx[4],
                              double dNdz[4]) {
  for (int i = 0; i < 4; i++) {
    dNdx[i] = node_xi[i] * (1.0 + eta * node_eta[i]) / 4.0 * (2.0 / a);
    dNdz[i] = node_eta[i] * (1.0 + xi * node_xi[i]) / 4.0 * (2.0 / b);
  }
}

/* 2x2 Gauss points; exact for every integrand below on a rectangle. */
static const double gauss_pt = 0.57735026918962576451; /* 1/sqrt(3) */

/* QM6 membrane (Taylor, Beresford, Wilson 1976): u = sum N_i u_i + (1 - xi^2) alpha_1 +
 * (1 - eta^2) alpha_2 per component, the four internal alphas condensed out. On a rectangle
 * it represents pure in-plane bending exactly, so slender in-plane modes do not lock. */
void fe_membrane_stiffness(double a, double b, double E, double nu, double c, double K[8][8]) {
  double D[9], Kf[12 * 12];
  fe_plane_stress(E * c / (1.0 - nu * nu), nu, D);
  memset(Kf, 0, sizeof Kf);
  double wgt = a * b / 4.0; /* Gauss weights 1 x det J */
  for (int gi = 0; gi < 2; gi++)
    for (int gj = 0; gj < 2; gj++) {
      double xi = gi ? gauss_pt : -gauss_pt, eta = gj ? gauss_pt : -gauss_pt;
      double dNdx[4], dNdz[4], B[3 * 12];
      shape_derivatives(a, b, xi, eta, dNdx, dNdz);
      memset(B, 0, sizeof B);
      for (int i = 0; i < 4; i++) {
        B[0 * 12 + 2 * i] = dNdx[i];     /* eps_xx = du_x/dx */
        B[1 * 12 + 2 * i + 1] = dNdz[i]; /* eps_zz = du_z/dz */
        B[2 * 12 + 2 * i] = dNdz[i];     /* gamma_xz = du_x/dz + du_z/dx */
        B[2 * 12 + 2 * i + 1] = dNdx[i];
      }
      /* incompatible modes: columns 8, 9 act on u_x, 10, 11 on u_z */
      double dP1dx = -2.0 * xi * (2.0 / a), dP2dz = -2.0 * eta * (2.0 / b);
      B[0 * 12 + 8] = dP1dx;
      B[2 * 12 + 9] = dP2dz;
      B[1 * 12 + 11] = dP2dz;
      B[2 * 12 + 10] = dP1dx;
      fe_add_btdb(3, 12, B, D, wgt, Kf);
    }
  fe_quad4_condense(Kf, &K[0][0]);
}

/* MITC4 (Dvorkin & Bathe 1984): bilinear w, theta_x, theta_z; curvatures from the rotations;
 * transverse shear strains taken at the edge midpoints (tying points) and interpolated,
 * gamma_xy linearly in eta from edges 1-2 / 4-3, gamma_zy linearly in xi from edges 1-4 / 2-3.
 * This removes shear locking for thin plates and passes the patch test. */
void fe_plate_stiffness(double a, double b, double E, double nu, double c, double kappa,
                        double K[12][12]) {
  double Db[9], Ds[4];
  fe_plane_stress(E * c * c * c / (12.0 * (1.0 - nu * nu)), nu, Db);
  double Gc = kappa * E / (2.0 * (1.0 + nu)) * c;
  Ds[0] = Ds[3] = Gc;
  Ds[1] = Ds[2] = 0.0;
  double Kf[12 * 12];
  memset(Kf, 0, sizeof Kf);
  double wgt = a * b / 4.0;

  /* tying-point shear strains as rows over the 12 DOFs (w_i: 3i, theta_x: 3i+1, theta_z: 3i+2)
   * gamma_xy = dw/dx - theta_z, gamma_zy = dw/dz + theta_x */
  double gA[12] = {0}, gC[12] = {0}, gD[12] = {0}, gB[12] = {0};
  gA[0] = -1.0 / a, gA[3] = 1.0 / a, gA[2] = -0.5, gA[5] = -0.5;  /* edge 1-2, eta = -1 */
  gC[9] = -1.0 / a, gC[6] = 1.0 / a, gC[8] = -0.5, gC[11] = -0.5; /* edge 4-3, eta = +1 */
  gD[0] = -1.0 / b, gD[9] = 1.0 / b, gD[1] = 0.5, gD[10] = 0.5;   /* edge 1-4, xi = -1 */
  gB[3] = -1.0 / b, gB[6] = 1.0 / b, gB[4] = 0.5, gB[7] = 0.5;    /* edge 2-3, xi = +1 */

  for (int gi = 0; gi < 2; gi++)
    for (int gj = 0; gj < 2; gj++) {
      double xi = gi ? gauss_pt : -gauss_pt, eta = gj ? gauss_pt : -gauss_pt;
      double dNdx[4], dNdz[4], Bb[3 * 12], Bs[2 * 12];
      shape_derivatives(a, b, xi, eta, dNdx, dNdz);
      memset(Bb, 0, sizeof Bb);
      for (int i = 0; i < 4; i++) {
        Bb[0 * 12 + 3 * i + 2] = -dNdx[i]; /* kappa_xx = -d theta_z/dx */
        Bb[1 * 12 + 3 * i + 1] = dNdz[i];  /* kappa_zz = d theta_x/dz */
        Bb[2 * 12 + 3 * i + 1] = dNdx[i];  /* kappa_xz = d theta_x/dx - d theta_z/dz */
        Bb[2 * 12 + 3 * i + 2] = -dNdz[i];
      }
      fe_add_btdb(3, 12, Bb, Db, wgt, Kf);
      for (int j = 0; j < 12; j++) {
        Bs[j] = 0.5 * (1.0 - eta) * gA[j] + 0.5 * (1.0 + eta) * gC[j];
        Bs[12 + j] = 0.5 * (1.0 - xi) * gD[j] + 0.5 * (1.0 + xi) * gB[j];
      }
      fe_add_btdb(2, 12, Bs, Ds, wgt, Kf);
    }
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++)
      K[i][j] = 0.5 * (Kf[i * 12 + j] + Kf[j * 12 + i]);
}
