/* Internal layout of the compiled model and of the data object (not part of the public API).
 * Flat arrays sized by counts, MuJoCo style. Body j is the child of hinge j (paper's
 * numbering i^-(j) = j, eq. 4); bodies are stored parents-first. */
#ifndef FLEXMB_MODEL_INTERNAL_H
#define FLEXMB_MODEL_INTERNAL_H

#include "flexmb/flexmb.h"

/* Mass description of one body about its frame origin, in its own frame. A rigid body is
 * the case s = 0. For a flexible body the sums run over the FE nodes (conventions §5) and are
 * computed once at compile time, so that per-step cost does not depend on the node count:
 *   m      = sum m_k
 *   S0     = sum m_k s_k0                       (first moment)
 *   D0     = sum m_k s_k0 s_k0^T                (second moment; inertia = tr(D) E - D)
 *   Psi    = sum m_k Phi_k                      (3 x s)
 *   Q0[i]  = sum m_k s_k0 Phi_{k,i}^T           (3 x 3 per mode)
 *   C[i,j] = sum m_k Phi_{k,i} Phi_{k,j}^T      (3 x 3 per mode pair)
 *   Maa    = sum m_k Phi_k^T Phi_k              (s x s)
 * Rigid body with centroid c and centroidal inertia Ic: S0 = m c, inertia about the origin
 * Io = Ic + m(|c|^2 E - c c^T) and D0 = tr(Io)/2 E - Io. */
/* most modes of a flexible body that carries child hinges (stack buffers in hinges.c) */
#define FMB_MAX_ATTACH_MODES 32

typedef struct fmb_body {
  char name[FMB_NAME_MAX];
  int nmodes; /* s */
  int dim;    /* 6 + s: size of V_j (eq. 16, 20) */
  int voff;   /* offset of V_j in the stacked V */
  double mass;
  double S0[3];
  double D0[9];
  double J0[9];         /* tr(D0) E - D0: inertia about the origin, body frame */
  double *Psi;          /* [3][s] */
  double *Q0;           /* [s][9] */
  double *C;            /* [s][s][9] */
  double *Cx;           /* [s][s][3] ax(C_ij - C_ji) = sum m Phi_j x Phi_i */
  double *Maa;          /* [s][s] */
  double *omega;        /* [s] rad/s */
  double *zeta;         /* [s] */
  double *phi_t;        /* [3][s] */
  double *phi_r;        /* [3][s] */
  int moves_hinge;      /* 1 if phi_t or phi_r is not zero (hinge-point deformation terms) */
  int n_attach;         /* attachment points of child hinges (flexible parents) */
  double *attach_point; /* [n_attach][3] */
  double *attach_phi_t; /* [n_attach][3][s] */
  double *attach_phi_r; /* [n_attach][3][s] */
  int has_tip;
  double *tip_phi; /* [3][s] mode shapes at the tip node */
} fmb_body;

typedef struct fmb_hinge {
  char name[FMB_NAME_MAX];
  fmb_hinge_type type; /* FREE or REVOLUTE after compile */
  int parent;          /* compiled body index, -1 = B0 */
  double D0[9];
  int d0_perm; /* 1 if D0 is a signed permutation: column c = d0_sign[c] e_{d0_row[c]} */
  int d0_row[3];
  double d0_sign[3];
  double p[3];
  double a[3];
  int attach; /* index of the parent's attachment point (flexible parent), -1 if none */
  int ps;     /* modes of a flexible parent (columns of the modal part of Gamma), else 0 */
  int mcoff;  /* offset of this hinge's Gamma modal columns (6 x ps) in fmb_data.mcol */
  int woff;   /* offset of W0 (6 x ny_parent) in fmb_data.W0 */
  int nq;     /* 6 (free) or 1 (revolute) */
  int yoff;   /* first coordinate of y_j = [q_j; a_j] (eq. 23) */
  int ny;     /* nq + s_j */
} fmb_hinge;

struct fmb_model {
  char name[FMB_NAME_MAX * 2];
  int n;    /* bodies = hinges */
  int ny;   /* generalized coordinates */
  int nvel; /* sum of body dims (size of V) */
  int nstate;
  fmb_body *body;
  fmb_hinge *hinge;
  char (*coord_name)[FMB_NAME_MAX]; /* [ny] */
  /* ancestor columns of each body: coordinates of every hinge on the path B0 -> B_j, in
   * root-to-leaf order; the parent's list is a prefix of the child's (eq. 79). */
  int *col_off; /* [n] offset into cols */
  int *ncol;    /* [n] */
  int *cols;    /* all lists */
  int *goff;    /* [n] offset of G_j (dim_j x ncol_j) in the G workspace */
  int gsize;
  int *uoff; /* [n] offset of U_j (dim_j x ny_j) */
  int usize;
  int *moff; /* [n] offset of M_j (dim_j x dim_j) */
  int msize;
  int *lambda;  /* [ny] parent coordinate in the coordinate tree (-1: root), lambda[i] < i */
  int *anc_off; /* [ny+1] ancestors of coordinate k: anc[anc_off[k] ..], nearest first */
  int *anc;
  int mcsize;  /* sum over hinges of 6 ps */
  int wsize;   /* sum over hinges on flexible parents of 6 ny_parent */
  int smax;    /* most modes of any body */
  int dmax;    /* largest body dimension */
  int *is_anc; /* [n][n] is_anc[k*n+j] = 1 if B_k < B_j */
  int has_ee;
  int ee_body;
  double ee_offset[3];
  double total_mass;
  double omega_max; /* highest modal frequency in the model (rad/s) */
};

struct fmb_data {
  const fmb_model *m;
  fmb_options opt;
  double t;
  double *state; /* [nstate] */
  fmb_input_fn input;
  void *input_user;
  /* kinematics, per body (hinges.c) */
  double *A;                /* [n][9] A_0j */
  struct fmb_hinge_kin *hk; /* [n] each hinge's kinematics inputs and outputs (hinges.h) */
  double *r;                /* [n][3] origin of the body frame */
  double *rij;              /* [n][3] r_ij of Gamma_ij */
  double *V;                /* [nvel] V_j = [v; omega; da] (eq. 16, 20) */
  double *beta;             /* [nvel] beta_ij (eq. 53, 54, 73) */
  double *U;                /* U_ij blocks, dim_j x ny_j at uoff[j] */
  /* body terms (body_inertia.c) */
  double *M;     /* M_j blocks, dim_j x dim_j at moff[j] */
  double *f;     /* [nvel] f_j (eq. 87, 90) */
  double *Qwork; /* [9 smax] deformed moments scratch */
  /* assembly (jourdain.c) */
  double *ghat;  /* [nvel] sum_l g_{j,l} (eq. 80, 102) */
  double *G;     /* G_j blocks, dim_j x ncol_j at goff[j] (eq. 79) */
  double *fstar; /* [nvel] f*_j (eq. 102) */
  double *H;     /* scratch dim_max x ny: M_j G_j */
  double *Kc;    /* composite K_j blocks at moff[j] (composite.c) */
  double *Fc;    /* [nvel] composite forces */
  double *U0;    /* [6 ny] motion columns at the inertial origin (composite.c) */
  double *mcol;  /* Gamma's modal columns for hinges on flexible parents (6 x ps each) */
  double *W0;    /* parent motion columns seen through such hinges, at the origin */
  double *Kd;    /* dense composite blocks of flexible bodies at moff[j] */
  /* articulated-body path (articulated.c) */
  double *Ia;     /* articulated inertias at moff[j] */
  double *pa;     /* [nvel] articulated bias forces */
  double *IaU;    /* Ia_j U_j at uoff[j] */
  double *Dfac;   /* Cholesky factors of D_j at dfoff[j] */
  int *dfoff;     /* [n] */
  double *uj;     /* [ny] */
  double *Irw;    /* [dmax^2] */
  double *Vd;     /* [nvel] body accelerations */
  double *abaw;   /* [7 ny_max] scratch of the articulated path */
  double *Z;      /* [ny][ny] eq. 95, 98, 100 */
  double *zbar;   /* [ny] z + f_ey (eq. 96, 99, 101, 104) */
  double *tau;    /* [ny] generalized hinge forces f_ey (eq. 85) */
  double *wrench; /* [6n] external wrench per body, inertial (eq. 87's f_i^o) */
  int wrench_any; /* 1 if the last inputs applied a non-zero wrench */
  double *ydd;    /* [ny] */
  double *solve_work;
  int *solve_iwork;
  int solver_iters;
  double power_in;       /* last evaluation: power of hinge forces and wrenches */
  double power_damp;     /* last evaluation: power dissipated by modal damping */
  double *scratch_state; /* [2 nstate] for outputs and steppers that need it */
  /* prescribed coordinates (forward.c) */
  unsigned char *presc; /* [ny] 1 if prescribed */
  int npresc;
  fmb_prescribe_fn presc_fn;
  void *presc_user;
  double *lambda; /* [ny] constraint forces */
  double *Zr;     /* [ny*ny] reduced matrix */
  double *zr;     /* [ny] reduced right-hand side */
  double *xr;     /* [ny] reduced solution */
  int *ridx;      /* [ny] free coordinates */
};

#endif
