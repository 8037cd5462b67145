/* System topology (§3.2): incidence matrix S (eq. 2), channel matrix T (eq. 6), the
 * ancestor relation of eq. 79-80, and the model's read-only accessors. */
#include <math.h>
#include <string.h>

#include "engine/model_internal.h"

/* the accessors' index checks (flexmb.h, "Out-of-range indices") */
#define BODY_OK(m, b) ((b) >= 0 && (b) < (m)->n)
#define HINGE_OK(m, j) ((j) >= 0 && (j) < (m)->n)
static void nan_fill(double *x, int n) {
  for (int k = 0; x && k < n; k++)
    x[k] = NAN;
}

/* eq. 2: S_ij = 1 if B_i = i+(j) (inboard), -1 if B_i = i-(j) (outboard, = B_j), else 0.
 * Rows B0..Bn, columns H1..Hn. */
void fmb_model_incidence(const fmb_model *m, double *S) {
  int n = m->n;
  memset(S, 0, sizeof(double) * (size_t)(n + 1) * (size_t)n);
  for (int j = 0; j < n; j++) {
    S[(m->hinge[j].parent + 1) * n + j] = 1.0;
    S[(j + 1) * n + j] = -1.0;
  }
}

/* eq. 6: T_ji = -1 if H_j lies on the path from B0 to B_i pointing away from B0 (every hinge
 * of a tree built from parent -> child pairs does), else 0. Rows hinges, columns bodies: the
 * hinges of column i are i's own and its ancestors', its parent chain. */
void fmb_model_channel(const fmb_model *m, double *T) {
  int n = m->n;
  memset(T, 0, sizeof(double) * (size_t)n * (size_t)n);
  for (int i = 0; i < n; i++)
    for (int j = i; j >= 0; j = m->hinge[j].parent)
      T[(size_t)j * (size_t)n + (size_t)i] = -1.0;
}

/* B_k < B_j (eq. 79): k on j's parent chain (bodies are stored parents-first, so the walk
 * stops once it passes below k). */
int fmb_model_is_ancestor(const fmb_model *m, int k, int j) {
  if (k < 0 || j < 0 || k >= m->n || j >= m->n)
    return 0;
  for (int q = m->hinge[j].parent; q >= k; q = m->hinge[q].parent)
    if (q == k)
      return 1;
  return 0;
}

int fmb_model_nbody(const fmb_model *m) {
  return m->n;
}
int fmb_model_nhinge(const fmb_model *m) {
  return m->n;
}
int fmb_model_ny(const fmb_model *m) {
  return m->ny;
}
int fmb_model_nq(const fmb_model *m) {
  return m->nq;
}
int fmb_model_nstate(const fmb_model *m) {
  return m->nstate;
}
const char *fmb_model_state_name(const fmb_model *m, int k) {
  return k >= 0 && k < m->nstate ? m->state_name[k] : NULL;
}
int fmb_model_find_state(const fmb_model *m, const char *name) {
  for (int k = 0; k < m->nstate; k++)
    if (strcmp(m->state_name[k], name) == 0)
      return k;
  return -1;
}
int fmb_model_coord_qidx(const fmb_model *m, int iy) {
  return iy >= 0 && iy < m->ny ? m->qidx[iy] : FMB_BAD_INDEX;
}
int fmb_model_find_coord_qidx(const fmb_model *m, const char *name) {
  int iy = fmb_model_find_coord(m, name);
  return iy >= 0 ? m->qidx[iy] : -1;
}
int fmb_model_hinge_qoff(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].qoff : -1;
}
int fmb_model_hinge_nqpos(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].npos + m->body[j].nmodes : -1;
}
fmb_attitude fmb_model_hinge_attitude(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? (fmb_attitude)m->hinge[j].attitude : FMB_ATTITUDE_NONE;
}
const char *fmb_model_name(const fmb_model *m) {
  return m->name;
}
const char *fmb_model_body_name(const fmb_model *m, int b) {
  return b >= 0 && b < m->n ? m->body[b].name : NULL;
}
const char *fmb_model_hinge_name(const fmb_model *m, int j) {
  return j >= 0 && j < m->n ? m->hinge[j].name : NULL;
}
const char *fmb_model_coord_name(const fmb_model *m, int iy) {
  return iy >= 0 && iy < m->ny ? m->coord_name[iy] : NULL;
}
int fmb_model_find_coord(const fmb_model *m, const char *name) {
  for (int i = 0; i < m->ny; i++)
    if (strcmp(m->coord_name[i], name) == 0)
      return i;
  return -1;
}
int fmb_model_find_hinge(const fmb_model *m, const char *name) {
  for (int j = 0; j < m->n; j++)
    if (strcmp(m->hinge[j].name, name) == 0)
      return j;
  int iy = fmb_model_find_coord(m, name);
  if (iy < 0)
    return -1;
  for (int j = 0; j < m->n; j++)
    if (iy >= m->hinge[j].yoff && iy < m->hinge[j].yoff + m->hinge[j].nq)
      return j;
  return -1;
}
int fmb_model_find_body(const fmb_model *m, const char *name) {
  for (int b = 0; b < m->n; b++)
    if (strcmp(m->body[b].name, name) == 0)
      return b;
  return -1;
}
int fmb_model_body_nmodes(const fmb_model *m, int b) {
  return BODY_OK(m, b) ? m->body[b].nmodes : -1;
}
int fmb_model_body_has_tip(const fmb_model *m, int b) {
  return BODY_OK(m, b) ? m->body[b].has_tip : 0;
}
fmb_hinge_type fmb_model_hinge_type(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].type : FMB_HINGE_NONE;
}
void fmb_model_hinge_axis(const fmb_model *m, int j, double axis[3]) {
  for (int k = 0; k < 3; k++)
    axis[k] = HINGE_OK(m, j) ? m->hinge[j].axis[k] : NAN;
}
double fmb_model_hinge_damping(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].damping : NAN;
}
int fmb_model_hinge_limits(const fmb_model *m, int j, double *lower, double *upper) {
  int ok = HINGE_OK(m, j);
  if (lower)
    *lower = ok ? m->hinge[j].lower : NAN;
  if (upper)
    *upper = ok ? m->hinge[j].upper : NAN;
  return ok ? m->hinge[j].has_limits : 0;
}
double fmb_model_hinge_effort(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].effort : NAN;
}

double fmb_model_hinge_velocity(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].velocity : NAN;
}
int fmb_model_hinge_parent(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].parent : FMB_BAD_INDEX;
}
int fmb_model_hinge_yoff(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].yoff : -1;
}
int fmb_model_hinge_ny(const fmb_model *m, int j) {
  return HINGE_OK(m, j) ? m->hinge[j].ny : -1;
}
double fmb_model_total_mass(const fmb_model *m) {
  return m->total_mass;
}
int fmb_model_ngeom(const fmb_model *m) {
  return m->ngeom;
}
const fmb_geom *fmb_model_geom(const fmb_model *m, int k) {
  return k >= 0 && k < m->ngeom ? &m->geom[k] : NULL;
}
int fmb_model_geom_body(const fmb_model *m, int k) {
  return k >= 0 && k < m->ngeom ? m->geom_body[k] : FMB_BAD_INDEX;
}
int fmb_model_nequiv_box(const fmb_model *m) {
  return m->nebox;
}
const fmb_geom *fmb_model_equiv_box(const fmb_model *m, int k) {
  return k >= 0 && k < m->nebox ? &m->ebox[k] : NULL;
}
int fmb_model_equiv_box_body(const fmb_model *m, int k) {
  return k >= 0 && k < m->nebox ? m->ebox_body[k] : FMB_BAD_INDEX;
}
int fmb_model_body_nnodes(const fmb_model *m, int body) {
  return BODY_OK(m, body) ? m->body[body].n_nodes : -1;
}
const double *fmb_model_body_node_pos(const fmb_model *m, int body) {
  return fmb_model_body_nnodes(m, body) > 0 ? m->body[body].node_pos : NULL;
}
const double *fmb_model_body_node_phi(const fmb_model *m, int body) {
  return fmb_model_body_nnodes(m, body) > 0 ? m->body[body].node_phi : NULL;
}
int fmb_model_body_nelem(const fmb_model *m, int body) {
  return BODY_OK(m, body) ? m->body[body].n_elem : -1;
}
const int *fmb_model_body_elements(const fmb_model *m, int body) {
  return fmb_model_body_nelem(m, body) > 0 ? m->body[body].elem : NULL;
}
double fmb_model_body_mass(const fmb_model *m, int b) {
  return BODY_OK(m, b) ? m->body[b].mass : NAN;
}
double fmb_model_mode_omega(const fmb_model *m, int b, int k) {
  return BODY_OK(m, b) && k >= 0 && k < m->body[b].nmodes ? m->body[b].omega[k] : NAN;
}
double fmb_model_mode_zeta(const fmb_model *m, int b, int k) {
  return BODY_OK(m, b) && k >= 0 && k < m->body[b].nmodes ? m->body[b].zeta[k] : NAN;
}
void fmb_model_body_com(const fmb_model *m, int b, double com[3]) {
  if (!BODY_OK(m, b)) {
    nan_fill(com, 3);
    return;
  }
  const fmbi_body *bd = &m->body[b];
  for (int r = 0; r < 3; r++)
    com[r] = bd->mass > 0 ? bd->S0[r] / bd->mass : 0.0;
}
/* parallel axes: J0 = Ic + m (|c|^2 E - c c^T), with J0 about the origin (model_internal.h) */
void fmb_model_body_inertia(const fmb_model *m, int b, double I[9]) {
  if (!BODY_OK(m, b)) {
    nan_fill(I, 9);
    return;
  }
  const fmbi_body *bd = &m->body[b];
  double c[3];
  fmb_model_body_com(m, b, c);
  double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 3; k++)
      I[3 * r + k] = bd->J0[3 * r + k] - bd->mass * ((r == k ? cc : 0.0) - c[r] * c[k]);
}
void fmb_model_hinge_frame(const fmb_model *m, int j, double D0[9], double p[3], double a[3]) {
  if (!HINGE_OK(m, j)) {
    nan_fill(D0, 9), nan_fill(p, 3), nan_fill(a, 3);
    return;
  }
  const fmbi_hinge *h = &m->hinge[j];
  for (int k = 0; k < 9 && D0; k++)
    D0[k] = h->D0[k];
  for (int k = 0; k < 3; k++) {
    if (p)
      p[k] = h->p[k];
    if (a)
      a[k] = h->a[k];
  }
}
int fmb_model_ee_body(const fmb_model *m) {
  return m->has_ee ? m->ee_body : -1;
}
int fmb_model_ee_offset(const fmb_model *m, double offset[3]) {
  for (int k = 0; k < 3; k++)
    offset[k] = m->has_ee ? m->ee_offset[k] : 0.0;
  return m->has_ee;
}
