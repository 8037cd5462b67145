/* Internals of the FE modal tool (docs/fe_modal.md): the plate as a structure, the
 * shift-invert block Lanczos solver. Not part of the public API. */
#ifndef FLEXMB_FE_INTERNAL_H
#define FLEXMB_FE_INTERNAL_H

#include <cholmod.h>

#include "fe_pencil.h"
#include "structure.h"
#include "flexmb/fe.h"
#include "util/errors.h" /* fmb_errorf: errors are filled by the one helper of every layer */

/* The plate's five DOFs per node: u_x, u_y (= w, out of plane), u_z, theta_x, theta_z (the
 * layout of fmb_fe_modes.shape), and each one's place among a structure node's six
 * (fe_elem3d.h): the drilling rotation theta_y is a DOF of the shell but not of the plate's
 * results. */
enum { FE_UX = 0, FE_UY = 1, FE_UZ = 2, FE_RX = 3, FE_RZ = 4, FE_NDOF = 5 };
static const int fe_plate_dof6[FE_NDOF] = {FE6_UX, FE6_UY, FE6_UZ, FE6_RX, FE6_RZ};

/* The plate's shells' drilling factor (fe_elem3d.h): the plate has no drilling stiffness of its
 * own, and the shell's default factor stiffens its in-plane modes by about 1e-9 relative
 * (docs/fe_modal.md §1); this one leaves them within the rounding floor. */
#define FE_PLATE_DRILL_FACTOR 1e-8

/* The plate as a structure built in code (fe_plate.c): the rectangle's mesh and boundary
 * conditions, assembled, constrained and factored by the structures' pipeline
 * (structure_assemble.c). */
typedef struct fe_model {
  fmb_fe_plate plate;
  int n_nodes;
  int n_dof;               /* unconstrained DOFs */
  const int *dof;          /* [n_nodes][6] reduced index, -1 if constrained (a.dof) */
  const double *node_pos;  /* [n_nodes][3] (mesh.x) */
  const double *node_mass; /* [n_nodes] lumped masses (a.tmass) */
  unsigned char *fixed;    /* [n_nodes] bit k: plate DOF k (FE_UX ..) constrained */
  double *mdiag;           /* [n_dof] lumped mass of each reduced DOF (0 for rotations) */
  double *mass;            /* [n_nodes] the mesher's masses, rho t a b / 4 per element corner */
  fe_smat mat;
  fe_sgroup groups[3];
  fe_structure s;
  fe_mesh mesh;
  fe_sasm a; /* the assembly and its pencil A = K - sigma M with its factor */
} fe_model;

/* Mesh the plate, apply the BC, assemble A = K - sigma M and factorize it. k_rel != 0 (tests
 * only) assembles K from element matrices whose every entry is changed by 1 +- k_rel, the
 * signs pseudo-random from k_seed and the same in every element: k_rel = DBL_EPSILON is one
 * bit of the element, the scale at which another formula for the same element differs. */
fmb_status fe_model_build(fe_model *fm, const fmb_fe_plate *p, double sigma, double k_rel,
                          unsigned long long k_seed, fmb_error *err);
void fe_model_free(fe_model *fm);
/* fmb_fe_solve on K perturbed at the scale k_rel (fe_model_build; 0: fmb_fe_solve itself): the
 * rounding floor of the modes measured (tests/fe/test_fe_wings.c). */
fmb_status fmbi_fe_solve_perturbed(const fmb_fe_plate *p, const fmb_fe_options *opt, double k_rel,
                                   unsigned long long k_seed, fmb_fe_modes **out, fmb_error *err);

/* Lowest n_modes eigenpairs of K x = lambda M x by block Lanczos on (K - sigma M)^-1 M.
 * lambda[n_modes] ascending, X[n_modes][n_dof] with X^T M X = I. */
typedef struct fe_lanczos_info {
  int basis_size;
  int n_solves;
} fe_lanczos_info;

/* The pencil as the solver sees it, apart from any one model: n_dof reduced DOFs, the mass
 * either diagonal (mdiag[n_dof], zero on DOFs without mass) or, mdiag NULL, n_mblk dense
 * symmetric blocks (block b over the DOFs mblk_dof[mblk_ptr[b] .. mblk_ptr[b + 1] - 1], at
 * most 6, its matrix at mblk_val + 36 b, row-major nb x nb); the Cholesky factor L of
 * K - sigma M (in cc) and the product y = K x of a block of ncol vectors. */
typedef struct fe_eig_op {
  int n_dof;
  const double *mdiag;
  int n_mblk;
  const int *mblk_ptr, *mblk_dof;
  const double *mblk_val;
  cholmod_common *cc;
  cholmod_factor *L;
  fmb_status (*kmult)(void *ctx, int ncol, const double *x, double *y, fmb_error *err);
  void *ctx;
  /* 1: the dense work by blocks (block CGS2 in one sweep of the basis per pass, dot
   * products with four partial sums, the Ritz vectors lifted from the kept full-space images
   * A^-1 P^T S V instead of new solves: n_dof x basis doubles more memory), structures' choice.
   * The same arithmetic up to rounding; 0, the plate tool's, lifts the Ritz vectors by new
   * solves, which leaves its massless rotations at their residual floor (the images leave
   * them up to ten times above it). */
  int blocked;
} fe_eig_op;

fmb_status fe_lanczos_op(const fe_eig_op *op, int n_modes, int block, int max_basis, double tol,
                         unsigned long seed, double *lambda, double *X, fe_lanczos_info *info,
                         fmb_error *err);
/* The solver's view of a pencil (blocked as the caller sets it afterwards: 0 here). */
void fe_pencil_op(fe_pencil *p, fe_eig_op *op);
/* fe_lanczos_op on the plate model's pencil */
fmb_status fe_lanczos(fe_model *fm, int n_modes, int block, int max_basis, double tol,
                      unsigned long seed, double *lambda, double *X, fe_lanczos_info *info,
                      fmb_error *err);

/* LAPACK (Fortran interface). */
void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w,
            double *work, const int *lwork, int *info);
void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a,
            const int *lda, double *b, const int *ldb, double *w, double *work, const int *lwork,
            int *info);

#endif /* FLEXMB_FE_INTERNAL_H */
