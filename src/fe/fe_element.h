/* Element stiffness matrices of the FE modal tool (fe_element.c, docs/fe_modal.md §1). */
#ifndef FLEXMB_FE_ELEMENT_H
#define FLEXMB_FE_ELEMENT_H

/* Node DOF layout: u_x, u_y (= w, out of plane), u_z, theta_x, theta_z. */
enum { FE_UX = 0, FE_UY = 1, FE_UZ = 2, FE_RX = 3, FE_RZ = 4, FE_NDOF = 5 };

/* Element stiffness of an a x b rectangle (a along x, b along z), element nodes
 * 1 (-,-), 2 (+,-), 3 (+,+), 4 (-,+) in (x, z).
 * Membrane QM6, DOFs [u_x1, u_z1, ..., u_x4, u_z4], thickness c (plane stress). */
void fe_membrane_stiffness(double a, double b, double E, double nu, double c, double K[8][8]);
/* Plate MITC4, DOFs [w1, theta_x1, theta_z1, ..., w4, theta_x4, theta_z4]. */
void fe_plate_stiffness(double a, double b, double E, double nu, double c, double kappa,
                        double K[12][12]);

#endif /* FLEXMB_FE_ELEMENT_H */
