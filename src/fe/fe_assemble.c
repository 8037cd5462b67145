/* Mesh, boundary conditions, lumped masses, assembly of A = K - sigma M and its CHOLMOD
 * factorization (docs/fe_modal.md §1-3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe_internal.h"

/* Node coordinates: exactly symmetric in x (x = 0 is a node line when nx is even) and
 * exactly 0 and L at the root and the tip. */
static double node_x(const fmb_fe_plate *p, int ix) {
  if (2 * ix == p->nx)
    return 0.0;
  if (ix == 0)
    return -0.5 * p->width;
  if (ix == p->nx)
    return 0.5 * p->width;
  return (double)(2 * ix - p->nx) * p->width / (2.0 * p->nx);
}

static double node_z(const fmb_fe_plate *p, int iz) {
  return iz == p->nz ? p->length : (double)iz * p->length / p->nz;
}

/* Constrained-DOF masks of the boundary conditions (fmb_fe_bc). */
static fmb_status apply_bc(const fmb_fe_plate *p, unsigned char *fixed, fmb_error *err) {
  const unsigned char all = (1u << FE_NDOF) - 1u;
  int nx = p->nx;
  memset(fixed, 0, (size_t)(nx + 1) * (size_t)(p->nz + 1));
  switch (p->bc) {
  case FMB_FE_BC_ROOT_CLAMPED:
    for (int ix = 0; ix <= nx; ix++)
      fixed[ix] = all;
    break;
  case FMB_FE_BC_ROOT_SEGMENT: {
    double tol = 1e-9 * p->width, half = 0.5 * p->segment_width;
    int count = 0;
    for (int ix = 0; ix <= nx; ix++)
      if (fabs(node_x(p, ix)) <= half + tol) {
        fixed[ix] = all;
        count++;
      }
    if (count < 2)
      return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "bc",
                        "root segment of width %g m holds %d root node(s) of a mesh with %d "
                        "elements across %g m: it must hold at least 2 (widen it, refine the "
                        "mesh, or use the point BC)",
                        p->segment_width, count, nx, p->width);
    break;
  }
  case FMB_FE_BC_POINT:
    if (nx % 2 != 0)
      return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "mesh",
                        "the point BC clamps the node (0, 0, 0): nx must be even, got %d", nx);
    fixed[nx / 2] = all;
    /* hold the drilling rotation about y at the point: u_z = 0 at both root neighbours */
    fixed[nx / 2 - 1] |= 1u << FE_UZ;
    fixed[nx / 2 + 1] |= 1u << FE_UZ;
    break;
  case FMB_FE_BC_FREE:
    break;
  default:
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "bc", "unknown boundary condition %d",
                      (int)p->bc);
  }
  return FMB_OK;
}

void fe_model_free(fe_model *fm) {
  if (!fm)
    return;
  fe_pencil_free(&fm->pen);
  free(fm->dof);
  free(fm->node_pos);
  free(fm->node_mass);
  free(fm->fixed);
  free(fm->mdiag);
  memset(fm, 0, sizeof *fm);
}

/* Nodes on the uniform nx x nz grid and their lumped masses: a quarter of the element mass
 * rho t a b per corner */
static void mesh_nodes(fe_model *fm) {
  const fmb_fe_plate *p = &fm->plate;
  int nx = p->nx, nz = p->nz, nnx = nx + 1;
  double a = p->width / nx, b = p->length / nz;
  double me = p->density * p->thickness * a * b; /* element mass, a quarter per corner */
  for (int iz = 0; iz <= nz; iz++)
    for (int ix = 0; ix <= nx; ix++) {
      int n = iz * nnx + ix;
      fm->node_pos[3 * n + 0] = node_x(p, ix);
      fm->node_pos[3 * n + 1] = 0.0;
      fm->node_pos[3 * n + 2] = node_z(p, iz);
      int cx = (ix == 0 || ix == nx) ? 1 : 2, cz = (iz == 0 || iz == nz) ? 1 : 2;
      fm->node_mass[n] = 0.25 * me * cx * cz;
    }
}

/* Reduced DOF numbers (constrained: -1) and the diagonal of M on them: the node's lumped mass
 * on its translations, 0 on its rotations (no rotary inertia) */
static fmb_status number_dofs(fe_model *fm, fmb_error *err) {
  int nn = fm->n_nodes, nd = 0;
  for (int n = 0; n < nn; n++)
    for (int k = 0; k < FE_NDOF; k++)
      fm->dof[n * FE_NDOF + k] = (fm->fixed[n] >> k) & 1u ? -1 : nd++;
  fm->n_dof = nd;
  if (nd == 0)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "bc", "every DOF is constrained");
  fm->mdiag = calloc((size_t)nd, sizeof(double));
  if (!fm->mdiag)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
  for (int n = 0; n < nn; n++)
    for (int k = FE_UX; k <= FE_UZ; k++)
      if (fm->dof[n * FE_NDOF + k] >= 0)
        fm->mdiag[fm->dof[n * FE_NDOF + k]] = fm->node_mass[n];
  return FMB_OK;
}

/* The upper triangle of A = K - sigma M as triplets: the membrane (u_x, u_z) and plate
 * (u_y, r_x, r_z) element matrices of every element, then -sigma M on the diagonal; k_rel != 0
 * changes every entry of the element matrices by that factor, with pseudo-random signs from
 * k_seed (perturb). Returns the number of entries. */
/* Every entry of the symmetric n x n matrix K times 1 + rel s, s = +-1 from a xorshift stream
 * of *x (the same for K_ij and K_ji) */
static void perturb(int n, double *K, double rel, unsigned long long *x) {
  for (int i = 0; i < n; i++)
    for (int j = i; j < n; j++) {
      *x ^= *x >> 12, *x ^= *x << 25, *x ^= *x >> 27; /* xorshift64 */
      double f = (*x * 2685821657736338717ULL) >> 63 ? 1.0 + rel : 1.0 - rel;
      K[i * n + j] *= f;
      if (i != j)
        K[j * n + i] *= f;
    }
}

static size_t element_triplets(const fe_model *fm, double k_rel, unsigned long long k_seed, int *Ti,
                               int *Tj, double *Tx) {
  const fmb_fe_plate *p = &fm->plate;
  int nx = p->nx, nz = p->nz, nnx = nx + 1;
  double a = p->width / nx, b = p->length / nz;
  /* one element matrix serves every element of the uniform mesh */
  double Km[8][8], Kb[12][12];
  fe_membrane_stiffness(a, b, p->youngs, p->poisson, p->thickness, Km);
  fe_plate_stiffness(a, b, p->youngs, p->poisson, p->thickness, p->shear_factor, Kb);
  if (k_rel != 0.0) { /* the same change in every element: it adds up over the mesh */
    unsigned long long x = k_seed ? k_seed : 1;
    perturb(8, &Km[0][0], k_rel, &x);
    perturb(12, &Kb[0][0], k_rel, &x);
  }
  size_t nt = 0;
  for (int ez = 0; ez < nz; ez++)
    for (int ex = 0; ex < nx; ex++) {
      int en[4] = {ez * nnx + ex, ez * nnx + ex + 1, (ez + 1) * nnx + ex + 1, (ez + 1) * nnx + ex};
      int gm[8], gb[12];
      for (int i = 0; i < 4; i++) {
        gm[2 * i] = fm->dof[en[i] * FE_NDOF + FE_UX];
        gm[2 * i + 1] = fm->dof[en[i] * FE_NDOF + FE_UZ];
        gb[3 * i] = fm->dof[en[i] * FE_NDOF + FE_UY];
        gb[3 * i + 1] = fm->dof[en[i] * FE_NDOF + FE_RX];
        gb[3 * i + 2] = fm->dof[en[i] * FE_NDOF + FE_RZ];
      }
      for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++)
          if (gm[i] >= 0 && gm[j] >= 0 && gm[i] <= gm[j]) {
            Ti[nt] = gm[i], Tj[nt] = gm[j], Tx[nt] = Km[i][j];
            nt++;
          }
      for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++)
          if (gb[i] >= 0 && gb[j] >= 0 && gb[i] <= gb[j]) {
            Ti[nt] = gb[i], Tj[nt] = gb[j], Tx[nt] = Kb[i][j];
            nt++;
          }
    }
  if (fm->pen.sigma != 0.0)
    for (int d = 0; d < fm->n_dof; d++)
      if (fm->mdiag[d] != 0.0) {
        Ti[nt] = d, Tj[nt] = d, Tx[nt] = -fm->pen.sigma * fm->mdiag[d];
        nt++;
      }
  return nt;
}

/* A = K - sigma M assembled (element_triplets) into CHOLMOD's sparse form and factored:
 * AMD ordering (deterministic, and fast enough for plate meshes); the failure of LL' proves
 * an eigenvalue below the shift */
static fmb_status assemble_factor(fe_model *fm, double sigma, double k_rel,
                                  unsigned long long k_seed, fmb_error *err) {
  int nd = fm->n_dof;
  size_t nel = (size_t)fm->plate.nx * (size_t)fm->plate.nz;
  size_t nzmax = nel * (36 + 78) + (size_t)nd;
  fe_pencil *pen = &fm->pen;
  fe_pencil_start(pen, nd, sigma);
  pen->mdiag = fm->mdiag;
  cholmod_triplet *T =
      cholmod_allocate_triplet((size_t)nd, (size_t)nd, nzmax, 1, CHOLMOD_REAL, &pen->cc);
  if (!T)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory assembling %d DOFs", nd);
  T->nnz = element_triplets(fm, k_rel, k_seed, T->i, T->j, T->x);
  if (fe_pencil_set(pen, &T))
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory assembling %d DOFs", nd);
  int rc = fe_pencil_factor(pen, NULL);
  if (rc > 0)
    return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "bc",
                      "K - sigma M (sigma = %g) is not positive definite: the boundary "
                      "conditions leave a rigid-body motion or the shift is too high",
                      sigma);
  if (rc < 0)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "",
                      "CHOLMOD factorization failed (%d DOFs, "
                      "status %d)",
                      nd, pen->cc.status);
  return FMB_OK;
}

/* Mesh, boundary conditions, DOFs and masses, then A = K - sigma M assembled and factored */
fmb_status fe_model_build(fe_model *fm, const fmb_fe_plate *p, double sigma, double k_rel,
                          unsigned long long k_seed, fmb_error *err) {
  memset(fm, 0, sizeof *fm);
  fm->plate = *p;
  int nn = (p->nx + 1) * (p->nz + 1);
  fm->n_nodes = nn;
  fm->dof = malloc(sizeof(int) * (size_t)nn * FE_NDOF);
  fm->node_pos = malloc(sizeof(double) * 3 * (size_t)nn);
  fm->node_mass = calloc((size_t)nn, sizeof(double));
  fm->fixed = malloc((size_t)nn);
  fmb_status st = FMB_OK;
  if (!fm->dof || !fm->node_pos || !fm->node_mass || !fm->fixed)
    st = fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory meshing %d nodes", nn);
  if (st == FMB_OK)
    st = apply_bc(p, fm->fixed, err);
  if (st == FMB_OK) {
    mesh_nodes(fm);
    st = number_dofs(fm, err);
  }
  if (st == FMB_OK)
    st = assemble_factor(fm, sigma, k_rel, k_seed, err);
  if (st != FMB_OK)
    fe_model_free(fm);
  return st;
}
