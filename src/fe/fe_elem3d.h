/* Element library of the 3-D structure FE model (docs/fe_modal.md): shells in any orientation,
 * frame beams, point masses, springs. Every function returns matrices in GLOBAL axes over the
 * six DOFs per node [u_x, u_y, u_z, theta_x, theta_y, theta_z] (node-major: DOF k of element
 * node a is row 6 a + k), row-major, so that the assembler only scatters them.
 * Masses are lumped (the modal format's model, docs/modal_format.md): a translational mass per
 * node, plus, where the element has one, a rotary inertia per node that the eigen-solve may
 * use but that the modal file cannot carry (the structure summary reports the difference). */
#ifndef FLEXMB_FE_ELEM3D_H
#define FLEXMB_FE_ELEM3D_H

enum { FE6_UX = 0, FE6_UY, FE6_UZ, FE6_RX, FE6_RY, FE6_RZ, FE6_NDOF };

typedef struct fe_material {
  double youngs;       /* E (Pa) */
  double poisson;      /* nu */
  double density;      /* rho (kg/m^3) */
  double shear_factor; /* Mindlin/Timoshenko shear correction (shells 5/6) */
} fe_material;

/* Flat shell quadrilateral (MITC4 bending + membrane, the plate tool's elements in a local
 * frame of the element's mean plane) with a small drilling stiffness (stated in the .c).
 * X: the four corners in order around the element; thickness t. K [24][24], global axes.
 * Returns 0, or -1 for a degenerate or strongly warped element. */
int fe_shell4_stiffness(const double X[4][3], double t, const fe_material *mat, double *K);
/* Flat shell triangle (corners X[3][3]), K [18][18]; same conventions. */
int fe_shell3_stiffness(const double X[3][3], double t, const fe_material *mat, double *K);
/* Lumped translational mass of a shell element per node: rho t area / nodes. */
double fe_shell_area(const double (*X)[3], int nodes);

/* 3-D frame beam between X[0] and X[1]: section area A, second moments Iy, Iz about the
 * section axes y', z' (y' from the orientation vector v, projected normal to the axis), torsion
 * constant J. Timoshenko when shear_factor > 0 (shear areas k A), Euler-Bernoulli when 0.
 * K [12][12] in global axes. Lumped mass rho A L / 2 per node (and rotary inertia about the
 * axis rho J L / 2, about the section axes rho I L / 2 per node in rot_inertia[2][3][3]). */
typedef struct fe_beam_section {
  double area, iy, iz, j;
  double v[3]; /* orientation vector: the section's y' axis is v made normal to the axis */
} fe_beam_section;
int fe_beam_stiffness(const double X[2][3], const fe_beam_section *s, const fe_material *mat,
                      double *K);

/* Spring between two nodes (or a node and ground): translational stiffness kt[3] and
 * rotational kr[3] along the axes R (row-major, columns the spring's axes, identity = global).
 * K [12][12] = [k, -k; -k, k] with k = blockdiag(R diag(kt) R^T, R diag(kr) R^T). */
void fe_spring_stiffness(const double kt[3], const double kr[3], const double R[9], double *K);

#endif /* FLEXMB_FE_ELEM3D_H */
