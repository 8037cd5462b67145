/* Eigen-decomposition of a symmetric 3x3 matrix (principal axes of an inertia tensor). */
#ifndef FLEXMB_SYM3_EIGEN_H
#define FLEXMB_SYM3_EIGEN_H

/* A = V diag(ev) V^T for symmetric A (row-major 3x3, its upper triangle read): V orthonormal with
 * det V = +1 (its columns the eigenvectors), by cyclic Jacobi rotations to the last bit. The
 * eigenvalues are in the order the rotations leave them, not sorted: each stays with the axis it
 * grew from, and a diagonal A gives V = E and ev = its diagonal, exactly. */
void fmbi_sym3_eigen(const double A[9], double V[9], double ev[3]);

#endif
