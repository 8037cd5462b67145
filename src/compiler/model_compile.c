/* Model compiler: fmb_model_spec -> immutable fmb_model.
 * Validates the description, merges welded bodies into composite rigid bodies (conventions §3:
 * B'10 joins B10 as B^10), orders the tree parents-first, lays out the generalized
 * coordinates (eq. 23) and precomputes the modal inertia invariants of every flexible body
 * (see model_internal.h), so that the per-step cost does not grow with the FE node count. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/model_internal.h"
#include "util/vec3.h"

static fmb_model *fail(fmb_error *err, const fmb_model_spec *spec, int line, const char *where,
                       const char *fmt, ...) {
  if (err) {
    fmb_error_clear(err);
    err->status = FMB_ERR_INPUT;
    snprintf(err->file, sizeof err->file, "%s", spec->file);
    err->line = line;
    snprintf(err->where, sizeof err->where, "%s", where);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
  }
  return NULL;
}

static int finite_n(const double *x, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return 0;
  return 1;
}

/* Eigenvalues of a symmetric 3x3 matrix (trigonometric method), ascending. */
static void sym3_eigenvalues(const double *A, double ev[3]) {
  double p1 = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
  double q = m3_trace(A) / 3.0;
  if (p1 == 0.0) {
    ev[0] = A[0], ev[1] = A[4], ev[2] = A[8];
  } else {
    double p2 =
        (A[0] - q) * (A[0] - q) + (A[4] - q) * (A[4] - q) + (A[8] - q) * (A[8] - q) + 2.0 * p1;
    double p = sqrt(p2 / 6.0);
    double B[9];
    for (int i = 0; i < 9; i++)
      B[i] = (A[i] - (i % 4 == 0 ? q : 0.0)) / p;
    double detB = B[0] * (B[4] * B[8] - B[5] * B[7]) - B[1] * (B[3] * B[8] - B[5] * B[6]) +
                  B[2] * (B[3] * B[7] - B[4] * B[6]);
    double rr = detB / 2.0;
    double phi = rr <= -1 ? M_PI / 3.0 : (rr >= 1 ? 0.0 : acos(rr) / 3.0);
    ev[2] = q + 2.0 * p * cos(phi);
    ev[0] = q + 2.0 * p * cos(phi + 2.0 * M_PI / 3.0);
    ev[1] = 3.0 * q - ev[0] - ev[2];
  }
  for (int i = 0; i < 2; i++)
    for (int j = i + 1; j < 3; j++)
      if (ev[j] < ev[i]) {
        double t = ev[i];
        ev[i] = ev[j];
        ev[j] = t;
      }
}

static int is_rotation(const double *R) {
  double RRt[9];
  m3_mul_bt(RRt, R, R);
  for (int i = 0; i < 9; i++)
    if (fabs(RRt[i] - (i % 4 == 0 ? 1.0 : 0.0)) > 1e-9)
      return 0;
  double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
               R[2] * (R[3] * R[7] - R[4] * R[6]);
  return fabs(det - 1.0) < 1e-9;
}

static int find_spec_body(const fmb_model_spec *s, const char *name) {
  for (int i = 0; i < s->n_bodies; i++)
    if (strcmp(s->bodies[i].name, name) == 0)
      return i;
  return -1;
}

/* Modal coordinate name: "a" + digits of the body name ("B11" -> "a11_2"), else name. */
static void modal_coord_name(char *out, size_t sz, const char *body, int k) {
  const char *digits = body;
  if (body[0] == 'B' && body[1] >= '0' && body[1] <= '9')
    digits = body + 1;
  char num[16];
  snprintf(num, sizeof num, "_%d", k + 1 > 99999 ? 99999 : k + 1);
  size_t nd = strlen(digits), room = sz - 1 - 1 - strlen(num);
  if (nd > room)
    nd = room;
  out[0] = 'a';
  memcpy(out + 1, digits, nd);
  strcpy(out + 1 + nd, num);
}

void fmb_model_free(fmb_model *m) {
  if (!m)
    return;
  for (int j = 0; j < m->n; j++) {
    fmb_body *b = &m->body[j];
    free(b->Psi);
    free(b->Q0);
    free(b->C);
    free(b->Cx);
    free(b->Maa);
    free(b->omega);
    free(b->zeta);
    free(b->phi_t);
    free(b->phi_r);
    free(b->tip_phi);
    free(b->attach_point);
    free(b->attach_phi_t);
    free(b->attach_phi_r);
  }
  free(m->body);
  free(m->hinge);
  free(m->coord_name);
  free(m->col_off);
  free(m->ncol);
  free(m->cols);
  free(m->goff);
  free(m->uoff);
  free(m->moff);
  free(m->lambda);
  free(m->anc_off);
  free(m->anc);
  free(m->is_anc);
  free(m);
}

/* Invariants of a flexible body (model_internal.h). Cost O(N s^2), once. */
static int compile_flexible(fmb_body *b, const fmb_body_spec *bs, const fmb_model_spec *spec,
                            fmb_error *err) {
  const fmb_modal *md = bs->modal;
  int s = md->n_modes, N = md->n_nodes;
  if (N < 1 || s < 0) {
    fail(err, spec, bs->line, bs->name, "modal data must have at least one node and s >= 0");
    return 0;
  }
  b->nmodes = s;
  b->dim = 6 + s;
  size_t s1 = s > 0 ? (size_t)s : 1;
  b->Psi = calloc(3 * s1, sizeof(double));
  b->Q0 = calloc(9 * s1, sizeof(double));
  b->C = calloc(9 * s1 * s1, sizeof(double));
  b->Cx = calloc(3 * s1 * s1, sizeof(double));
  b->Maa = calloc(s1 * s1, sizeof(double));
  b->omega = calloc(s1, sizeof(double));
  b->zeta = calloc(s1, sizeof(double));
  b->phi_t = calloc(3 * s1, sizeof(double));
  b->phi_r = calloc(3 * s1, sizeof(double));
  b->tip_phi = calloc(3 * s1, sizeof(double));
  if (!b->Psi || !b->Q0 || !b->C || !b->Cx || !b->Maa || !b->omega || !b->zeta || !b->phi_t ||
      !b->phi_r || !b->tip_phi) {
    fail(err, spec, bs->line, bs->name, "out of memory");
    err->status = FMB_ERR_NOMEM;
    return 0;
  }
  b->mass = 0;
  memset(b->S0, 0, sizeof b->S0);
  memset(b->D0, 0, sizeof b->D0);
  for (int k = 0; k < N; k++) {
    double mk = md->node_mass[k];
    const double *x = md->node_pos + 3 * k;
    const double *P = md->phi + (size_t)k * 3 * s; /* Phi_k, 3 x s row-major */
    if (!(mk > 0) || !isfinite(mk) || !finite_n(x, 3) || !finite_n(P, 3 * s)) {
      fail(err, spec, bs->line, bs->name,
           "modal data node %d: mass must be finite and > 0 and positions and mode shapes "
           "finite",
           k + 1);
      return 0;
    }
    b->mass += mk;
    for (int r = 0; r < 3; r++) {
      b->S0[r] += mk * x[r];
      for (int c = 0; c < 3; c++)
        b->D0[3 * r + c] += mk * x[r] * x[c];
    }
    for (int i = 0; i < s; i++) {
      double pi[3] = {P[i], P[s + i], P[2 * s + i]};
      for (int r = 0; r < 3; r++) {
        b->Psi[r * s + i] += mk * pi[r];
        for (int c = 0; c < 3; c++)
          b->Q0[9 * i + 3 * r + c] += mk * x[r] * pi[c];
      }
      for (int j = 0; j < s; j++) {
        double pj[3] = {P[j], P[s + j], P[2 * s + j]};
        double *Cij = b->C + 9 * ((size_t)i * s + j);
        for (int r = 0; r < 3; r++)
          for (int c = 0; c < 3; c++)
            Cij[3 * r + c] += mk * pi[r] * pj[c];
        b->Maa[i * s + j] += mk * v3_dot(pi, pj);
      }
    }
  }
  /* Cx_ij = sum m Phi_j x Phi_i = ax(C_ij - C_ji) = (X32, X13, X21) of X = C_ij - C_ji, the
   * Coriolis coupling of modes i and j (body_inertia.c) */
  for (int i = 0; i < s; i++)
    for (int j = 0; j < s; j++) {
      const double *Cij = b->C + 9 * ((size_t)i * s + j), *Cji = b->C + 9 * ((size_t)j * s + i);
      double *x = b->Cx + 3 * ((size_t)i * s + j);
      x[0] = Cij[7] - Cji[7];
      x[1] = Cij[2] - Cji[2];
      x[2] = Cij[3] - Cji[3];
    }
  double omax = 0;
  for (int i = 0; i < s; i++) {
    if (!isfinite(md->freq_hz[i]) || md->freq_hz[i] < 0 || !isfinite(md->zeta[i]) ||
        md->zeta[i] < 0) {
      fail(err, spec, bs->line, bs->name,
           "mode %d: frequency and damping ratio must be finite and >= 0", i + 1);
      return 0;
    }
    b->omega[i] = 2.0 * M_PI * md->freq_hz[i];
    b->zeta[i] = md->zeta[i];
    if (b->omega[i] > omax)
      omax = b->omega[i];
  }
  (void)omax;
  for (int i = 0; i < 3 * s; i++) {
    b->phi_t[i] = md->phi_t ? md->phi_t[i] : 0.0;
    b->phi_r[i] = md->phi_r ? md->phi_r[i] : 0.0;
    if (!isfinite(b->phi_t[i]) || !isfinite(b->phi_r[i])) {
      fail(err, spec, bs->line, bs->name, "hinge-point modal matrices must be finite");
      return 0;
    }
  }
  /* modes that move the hinge point use the deformation terms of eq. 55-73 (hinges.c) */
  b->moves_hinge = 0;
  for (int i = 0; i < 3 * s; i++)
    if (b->phi_t[i] != 0.0 || b->phi_r[i] != 0.0)
      b->moves_hinge = 1;
  /* The floating frame origin is the hinge point (conventions §3): the FE frame's hinge point
   * must be its origin. */
  if (fabs(md->hinge_point[0]) + fabs(md->hinge_point[1]) + fabs(md->hinge_point[2]) > 1e-12) {
    fail(err, spec, bs->line, bs->name,
         "modal data hinge point must be the floating-frame origin (got [%g, %g, %g])",
         md->hinge_point[0], md->hinge_point[1], md->hinge_point[2]);
    return 0;
  }
  b->n_attach = md->n_attach > 0 ? md->n_attach : 0;
  if (b->n_attach > 0) {
    size_t na = (size_t)b->n_attach, sz = 3 * na * (size_t)s;
    b->attach_point = malloc(sizeof(double) * 3 * na);
    b->attach_phi_t = calloc(sz ? sz : 1, sizeof(double));
    b->attach_phi_r = calloc(sz ? sz : 1, sizeof(double));
    if (!b->attach_point || !b->attach_phi_t || !b->attach_phi_r) {
      fail(err, spec, bs->line, bs->name, "out of memory");
      return 0;
    }
    memcpy(b->attach_point, md->attach_point, sizeof(double) * 3 * na);
    memcpy(b->attach_phi_t, md->attach_phi_t, sizeof(double) * sz);
    memcpy(b->attach_phi_r, md->attach_phi_r, sizeof(double) * sz);
    for (size_t q = 0; q < 3 * na; q++)
      if (!isfinite(b->attach_point[q])) {
        fail(err, spec, bs->line, bs->name, "attachment points must be finite");
        return 0;
      }
    for (size_t q = 0; q < sz; q++)
      if (!isfinite(b->attach_phi_t[q]) || !isfinite(b->attach_phi_r[q])) {
        fail(err, spec, bs->line, bs->name, "attachment mode matrices must be finite");
        return 0;
      }
  }
  b->has_tip = 0;
  if (bs->has_tip) {
    double best = INFINITY;
    int kb = -1;
    for (int k = 0; k < N; k++) {
      double dx[3];
      v3_sub(dx, md->node_pos + 3 * k, bs->tip_point);
      double dd = sqrt(v3_dot(dx, dx));
      if (dd < best)
        best = dd, kb = k;
    }
    double scale = 1.0 + sqrt(v3_dot(bs->tip_point, bs->tip_point));
    if (kb < 0 || best > 1e-6 * scale) {
      fail(err, spec, bs->line, bs->name,
           "tip point [%g, %g, %g] is not an FE node (nearest node is %g m away)", bs->tip_point[0],
           bs->tip_point[1], bs->tip_point[2], best);
      return 0;
    }
    memcpy(b->tip_phi, md->phi + (size_t)kb * 3 * s, 3 * (size_t)s * sizeof(double));
    b->has_tip = 1;
  }
  return 1;
}

/* Rigid body about its frame origin from mass, centroid and centroidal inertia. */
static void rigid_moments(double m, const double *c, const double *Ic, double *S0, double *D0) {
  double Io[9];
  double cc = v3_dot(c, c);
  for (int r = 0; r < 3; r++) {
    S0[r] = m * c[r];
    for (int k = 0; k < 3; k++)
      Io[3 * r + k] = Ic[3 * r + k] + m * ((r == k ? cc : 0.0) - c[r] * c[k]);
  }
  double ht = 0.5 * m3_trace(Io);
  for (int i = 0; i < 9; i++)
    D0[i] = (i % 4 == 0 ? ht : 0.0) - Io[i];
}

fmb_model *fmb_model_compile(const fmb_model_spec *spec, fmb_error *err) {
  if (err)
    fmb_error_clear(err);
  int nb = spec->n_bodies, nh = spec->n_hinges;
  if (nb < 1)
    return fail(err, spec, 0, "bodies", "a model needs at least one body");
  /* --- names --- */
  for (int i = 0; i < nb; i++) {
    const fmb_body_spec *b = &spec->bodies[i];
    if (b->name[0] == '\0')
      return fail(err, spec, b->line, "bodies", "body %d has no name", i + 1);
    if (strcmp(b->name, "B0") == 0)
      return fail(err, spec, b->line, b->name, "B0 is the inertial frame and cannot be a body");
    for (int k = 0; k < i; k++)
      if (strcmp(spec->bodies[k].name, b->name) == 0)
        return fail(err, spec, b->line, b->name, "body name defined twice");
  }
  for (int j = 0; j < nh; j++) {
    const fmb_hinge_spec *h = &spec->hinges[j];
    for (int k = 0; k < j; k++)
      if (strcmp(spec->hinges[k].name, h->name) == 0)
        return fail(err, spec, h->line, h->name, "hinge name defined twice");
  }
  /* --- hinge ends, one parent per body --- */
  int *parent_h = malloc(sizeof(int) * (size_t)nb); /* spec hinge whose child is body i */
  int *hpar = malloc(sizeof(int) * (size_t)(nh > 0 ? nh : 1));
  int *hchi = malloc(sizeof(int) * (size_t)(nh > 0 ? nh : 1));
  int *owner = malloc(sizeof(int) * (size_t)nb);        /* compiled owner (spec index) */
  double *oR = malloc(sizeof(double) * 9 * (size_t)nb); /* body frame -> owner frame */
  double *ot = malloc(sizeof(double) * 3 * (size_t)nb);
  int *order = malloc(sizeof(int) * (size_t)nb);
  int *cidx = malloc(sizeof(int) * (size_t)nb); /* spec body -> compiled index (owner's) */
  fmb_model *m = calloc(1, sizeof *m);
  fmb_model *res = NULL;
  if (!parent_h || !hpar || !hchi || !owner || !oR || !ot || !order || !cidx || !m) {
    fail(err, spec, 0, "", "out of memory");
    if (err)
      err->status = FMB_ERR_NOMEM;
    goto done;
  }
  for (int i = 0; i < nb; i++)
    parent_h[i] = -1;
  for (int j = 0; j < nh; j++) {
    const fmb_hinge_spec *h = &spec->hinges[j];
    hpar[j] = strcmp(h->parent, "B0") == 0 ? -1 : find_spec_body(spec, h->parent);
    if (hpar[j] == -2 || (hpar[j] == -1 && strcmp(h->parent, "B0") != 0)) {
      fail(err, spec, h->line, h->name, "parent body '%s' does not exist", h->parent);
      goto done;
    }
    hchi[j] = find_spec_body(spec, h->child);
    if (hchi[j] < 0) {
      fail(err, spec, h->line, h->name, "child body '%s' does not exist%s", h->child,
           strcmp(h->child, "B0") == 0 ? " (B0 is the inertial frame)" : "");
      goto done;
    }
    if (hpar[j] == hchi[j]) {
      fail(err, spec, h->line, h->name, "hinge connects body '%s' to itself", h->child);
      goto done;
    }
    if (parent_h[hchi[j]] >= 0) {
      fail(err, spec, h->line, h->name,
           "body '%s' has two parents: hinge '%s' already connects it to '%s'", h->child,
           spec->hinges[parent_h[hchi[j]]].name, spec->hinges[parent_h[hchi[j]]].parent);
      goto done;
    }
    parent_h[hchi[j]] = j;
    if (!finite_n(h->D0, 9) || !finite_n(h->p, 3) || !finite_n(h->a, 3)) {
      fail(err, spec, h->line, h->name, "D0, p and a must be finite");
      goto done;
    }
    if (!is_rotation(h->D0)) {
      fail(err, spec, h->line, h->name, "D0 is not a rotation matrix (orthonormal, det +1)");
      goto done;
    }
    if (h->type == FMB_HINGE_FREE) {
      if (hpar[j] != -1) {
        fail(err, spec, h->line, h->name, "a free hinge must have parent B0 (got '%s')", h->parent);
        goto done;
      }
      double E[9];
      m3_identity(E);
      int nontrivial = 0;
      for (int k = 0; k < 9; k++)
        nontrivial |= h->D0[k] != E[k];
      for (int k = 0; k < 3; k++)
        nontrivial |= h->p[k] != 0.0 || h->a[k] != 0.0;
      if (nontrivial) {
        fail(err, spec, h->line, h->name,
             "a free hinge has q = [r; Psi] of the child frame itself: D0 must be E and p, a "
             "zero");
        goto done;
      }
    } else if (h->type != FMB_HINGE_REVOLUTE && h->type != FMB_HINGE_FIXED) {
      fail(err, spec, h->line, h->name, "unknown hinge type");
      goto done;
    }
  }
  for (int i = 0; i < nb; i++)
    if (parent_h[i] < 0) {
      fail(err, spec, spec->bodies[i].line, spec->bodies[i].name,
           "body is detached: no hinge has it as child");
      goto done;
    }
  /* --- cycles: the parent chain of every body must reach B0 --- */
  for (int i = 0; i < nb; i++) {
    int b = i, steps = 0;
    while (b >= 0 && steps <= nb) {
      b = hpar[parent_h[b]];
      steps++;
    }
    if (b >= 0) {
      const fmb_hinge_spec *h = &spec->hinges[parent_h[i]];
      fail(err, spec, h->line, h->name,
           "topology has a cycle through body '%s': it is not connected to B0", h->child);
      goto done;
    }
  }
  /* --- welds: owner of each body and its frame in the owner's frame --- */
  for (int i = 0; i < nb; i++) {
    int b = i;
    double R[9], t[3];
    m3_identity(R);
    v3_set(t, 0, 0, 0);
    while (spec->hinges[parent_h[b]].type == FMB_HINGE_FIXED) {
      const fmb_hinge_spec *h = &spec->hinges[parent_h[b]];
      if (hpar[parent_h[b]] < 0) {
        fail(err, spec, h->line, h->name, "a fixed hinge must have a body as parent, not B0");
        goto done;
      }
      if (spec->bodies[b].modal) {
        fail(err, spec, h->line, h->name, "flexible body '%s' cannot be welded", h->child);
        goto done;
      }
      /* child frame in parent frame: x_P = D0 x_C + (p + D0 a); compose. */
      double R2[9], t2[3], Da[3];
      m3_mul(R2, h->D0, R);
      m3_mulv(Da, h->D0, h->a);
      m3_mulv(t2, h->D0, t);
      v3_add(t2, t2, Da);
      v3_add(t2, t2, h->p);
      memcpy(R, R2, sizeof R);
      v3_copy(t, t2);
      b = hpar[parent_h[b]];
    }
    if (b != i && spec->bodies[b].modal) {
      fail(err, spec, spec->bodies[i].line, spec->bodies[i].name,
           "cannot weld to flexible body '%s'", spec->bodies[b].name);
      goto done;
    }
    owner[i] = b;
    memcpy(oR + 9 * i, R, sizeof R);
    v3_copy(ot + 3 * i, t);
  }
  /* --- rigid body validation --- */
  for (int i = 0; i < nb; i++) {
    const fmb_body_spec *b = &spec->bodies[i];
    if (b->modal)
      continue;
    if (!isfinite(b->mass) || !(b->mass > 0)) {
      fail(err, spec, b->line, b->name, "mass must be finite and > 0, got %g", b->mass);
      goto done;
    }
    if (!finite_n(b->inertia, 9) || !finite_n(b->com, 3)) {
      fail(err, spec, b->line, b->name, "inertia and centroid must be finite");
      goto done;
    }
    const double *I = b->inertia;
    double sc = fabs(I[0]) + fabs(I[4]) + fabs(I[8]);
    if (fabs(I[1] - I[3]) > 1e-12 * sc || fabs(I[2] - I[6]) > 1e-12 * sc ||
        fabs(I[5] - I[7]) > 1e-12 * sc) {
      fail(err, spec, b->line, b->name, "inertia tensor is not symmetric");
      goto done;
    }
    double ev[3];
    sym3_eigenvalues(I, ev);
    if (!(ev[0] > 0)) {
      fail(err, spec, b->line, b->name,
           "inertia tensor is not positive definite (smallest principal moment %g kg m^2)", ev[0]);
      goto done;
    }
    if (ev[0] + ev[1] < ev[2] * (1.0 - 1e-12)) {
      fail(err, spec, b->line, b->name,
           "inertia tensor violates the triangle inequality (principal moments %g, %g, %g): "
           "no mass distribution has it",
           ev[0], ev[1], ev[2]);
      goto done;
    }
  }
  /* --- compiled order: non-welded bodies, parents first, file order otherwise --- */
  int n = 0;
  {
    char *placed = calloc((size_t)nb, 1);
    if (!placed) {
      fail(err, spec, 0, "", "out of memory");
      goto done;
    }
    int progress = 1;
    while (progress) {
      progress = 0;
      for (int i = 0; i < nb; i++) {
        if (placed[i] || owner[i] != i)
          continue;
        int ph = parent_h[i];
        int pb = hpar[ph] < 0 ? -1 : owner[hpar[ph]];
        if (pb < 0 || placed[pb]) {
          placed[i] = 1;
          cidx[i] = n;
          order[n++] = i;
          progress = 1;
        }
      }
    }
    free(placed);
  }
  for (int i = 0; i < nb; i++)
    if (owner[i] != i)
      cidx[i] = cidx[owner[i]];
  m->n = n;
  snprintf(m->name, sizeof m->name, "%s", spec->name);
  m->body = calloc((size_t)n, sizeof(fmb_body));
  m->hinge = calloc((size_t)n, sizeof(fmb_hinge));
  if (!m->body || !m->hinge) {
    fail(err, spec, 0, "", "out of memory");
    goto done;
  }
  /* --- bodies (composites for welds) --- */
  m->total_mass = 0;
  for (int c = 0; c < n; c++) {
    int i = order[c];
    fmb_body *b = &m->body[c];
    const fmb_body_spec *bs = &spec->bodies[i];
    snprintf(b->name, sizeof b->name, "%s", bs->name);
    if (bs->modal) {
      if (!compile_flexible(b, bs, spec, err))
        goto done;
    } else {
      b->nmodes = 0;
      b->dim = 6;
      b->mass = 0;
      for (int k = 0; k < nb; k++) {
        if (owner[k] != i)
          continue;
        /* member k: centroid and inertia in the owner frame (parallel-axis theorem). */
        const fmb_body_spec *mk = &spec->bodies[k];
        const double *R = oR + 9 * k;
        double ck[3], RI[9], Ic[9], S0k[3], D0k[9];
        m3_mulv(ck, R, mk->com);
        v3_add(ck, ck, ot + 3 * k);
        m3_mul(RI, R, mk->inertia);
        m3_mul_bt(Ic, RI, R);
        rigid_moments(mk->mass, ck, Ic, S0k, D0k);
        b->mass += mk->mass;
        v3_add(b->S0, b->S0, S0k);
        for (int q = 0; q < 9; q++)
          b->D0[q] += D0k[q];
      }
    }
    m->total_mass += b->mass;
  }
  /* --- hinges: re-parent to owners; coordinates --- */
  int ny = 0, nvel = 0;
  for (int c = 0; c < n; c++) {
    int i = order[c];
    const fmb_hinge_spec *hs = &spec->hinges[parent_h[i]];
    fmb_hinge *h = &m->hinge[c];
    snprintf(h->name, sizeof h->name, "%s", hs->name);
    h->type = hs->type;
    int ps = hpar[parent_h[i]];
    h->parent = ps < 0 ? -1 : cidx[ps];
    /* parent frame -> owner frame: D0' = R D0, p' = t + R p */
    if (ps >= 0 && owner[ps] != ps) {
      m3_mul(h->D0, oR + 9 * ps, hs->D0);
      m3_mulv(h->p, oR + 9 * ps, hs->p);
      v3_add(h->p, h->p, ot + 3 * ps);
    } else {
      memcpy(h->D0, hs->D0, sizeof h->D0);
      v3_copy(h->p, hs->p);
    }
    v3_copy(h->a, hs->a);
    h->attach = -1;
    h->ps = 0;
    if (h->parent >= 0 && m->body[h->parent].nmodes > 0) {
      /* a hinge on a flexible parent sits at one of its attachment points */
      const fmb_body *pb = &m->body[h->parent];
      double best = INFINITY;
      for (int q = 0; q < pb->n_attach; q++) {
        double dx[3];
        v3_sub(dx, pb->attach_point + 3 * q, h->p);
        double dd = sqrt(v3_dot(dx, dx));
        if (dd < best)
          best = dd, h->attach = q;
      }
      if (h->attach < 0 || best > 1e-9 * (1.0 + sqrt(v3_dot(h->p, h->p)))) {
        fail(err, spec, hs->line, hs->name,
             "parent body '%s' is flexible: the hinge point p = [%g, %g, %g] must be one of "
             "its attachment points (modal data 'attachments'; %d given%s)",
             pb->name, h->p[0], h->p[1], h->p[2], pb->n_attach, pb->n_attach ? ", none at p" : "");
        h->attach = -1;
        goto done;
      }
      if (pb->nmodes > FMB_MAX_ATTACH_MODES) {
        fail(err, spec, hs->line, hs->name,
             "parent body '%s' has %d modes: a body that carries hinges may have at most %d",
             pb->name, pb->nmodes, FMB_MAX_ATTACH_MODES);
        h->attach = -1;
        goto done;
      }
      h->ps = pb->nmodes;
    }
    h->nq = h->type == FMB_HINGE_FREE ? 6 : 1;
    h->yoff = ny;
    h->ny = h->nq + m->body[c].nmodes;
    ny += h->ny;
    m->body[c].voff = nvel;
    nvel += m->body[c].dim;
  }
  m->ny = ny;
  m->nvel = nvel;
  m->nstate = 2 * ny + 2;
  m->coord_name = calloc((size_t)(ny > 0 ? ny : 1), sizeof *m->coord_name);
  if (!m->coord_name) {
    fail(err, spec, 0, "", "out of memory");
    goto done;
  }
  for (int c = 0; c < n; c++) {
    int i = order[c];
    const fmb_hinge_spec *hs = &spec->hinges[parent_h[i]];
    fmb_hinge *h = &m->hinge[c];
    for (int k = 0; k < h->nq; k++) {
      if (hs->coord[k][0] == '\0') {
        fail(err, spec, hs->line, hs->name, "coordinate %d has no name", k + 1);
        goto done;
      }
      snprintf(m->coord_name[h->yoff + k], FMB_NAME_MAX, "%s", hs->coord[k]);
    }
    for (int k = 0; k < m->body[c].nmodes; k++)
      modal_coord_name(m->coord_name[h->yoff + h->nq + k], FMB_NAME_MAX, m->body[c].name, k);
  }
  for (int a = 0; a < ny; a++)
    for (int b = 0; b < a; b++)
      if (strcmp(m->coord_name[a], m->coord_name[b]) == 0) {
        fail(err, spec, 0, m->coord_name[a], "coordinate name used twice");
        goto done;
      }
  /* --- ancestor lists (eq. 79: B_k < B_j) and G layout --- */
  m->col_off = calloc((size_t)n, sizeof(int));
  m->ncol = calloc((size_t)n, sizeof(int));
  m->goff = calloc((size_t)n, sizeof(int));
  m->is_anc = calloc((size_t)n * (size_t)n, sizeof(int));
  int total_cols = 0;
  for (int c = 0; c < n; c++) {
    int p = m->hinge[c].parent;
    m->ncol[c] = (p >= 0 ? m->ncol[p] : 0) + m->hinge[c].ny;
    total_cols += m->ncol[c];
  }
  m->cols = calloc((size_t)(total_cols > 0 ? total_cols : 1), sizeof(int));
  if (!m->col_off || !m->ncol || !m->goff || !m->is_anc || !m->cols) {
    fail(err, spec, 0, "", "out of memory");
    goto done;
  }
  int off = 0, goff = 0;
  for (int c = 0; c < n; c++) {
    int p = m->hinge[c].parent;
    m->col_off[c] = off;
    int k = 0;
    if (p >= 0) {
      memcpy(m->cols + off, m->cols + m->col_off[p], sizeof(int) * (size_t)m->ncol[p]);
      k = m->ncol[p];
      for (int q = 0; q < n; q++)
        m->is_anc[q * n + c] = m->is_anc[q * n + p];
      m->is_anc[p * n + c] = 1;
    }
    for (int q = 0; q < m->hinge[c].ny; q++)
      m->cols[off + k + q] = m->hinge[c].yoff + q;
    off += m->ncol[c];
    m->goff[c] = goff;
    goff += m->body[c].dim * m->ncol[c];
  }
  m->gsize = goff;
  m->uoff = calloc((size_t)n, sizeof(int));
  m->moff = calloc((size_t)n, sizeof(int));
  if (!m->uoff || !m->moff) {
    fail(err, spec, 0, "", "out of memory");
    goto done;
  }
  m->lambda = calloc((size_t)(ny > 0 ? ny : 1), sizeof(int));
  if (!m->lambda) {
    fail(err, spec, 0, "", "out of memory");
    goto done;
  }
  for (int c = 0; c < n; c++) {
    const fmb_hinge *hc = &m->hinge[c];
    int p = hc->parent;
    for (int q = 0; q < hc->ny; q++)
      m->lambda[hc->yoff + q] =
          q > 0 ? hc->yoff + q - 1 : (p >= 0 ? m->hinge[p].yoff + m->hinge[p].ny - 1 : -1);
  }
  m->anc_off = calloc((size_t)ny + 1, sizeof(int));
  m->anc = calloc((size_t)ny * (size_t)(ny + 1) / 2 + 1, sizeof(int));
  if (!m->anc_off || !m->anc) {
    fail(err, spec, 0, "", "out of memory");
    goto done;
  }
  {
    int off = 0;
    for (int k = 0; k < ny; k++) {
      m->anc_off[k] = off;
      for (int i = m->lambda[k]; i >= 0; i = m->lambda[i])
        m->anc[off++] = i;
    }
    m->anc_off[ny] = off;
  }
  m->mcsize = m->wsize = 0;
  for (int c = 0; c < n; c++) {
    fmb_hinge *hc = &m->hinge[c];
    hc->mcoff = m->mcsize;
    hc->woff = m->wsize;
    if (hc->ps > 0) {
      m->mcsize += 6 * hc->ps;
      m->wsize += 6 * m->hinge[hc->parent].ny;
    }
  }
  m->usize = m->msize = m->smax = m->dmax = 0;
  for (int c = 0; c < n; c++) {
    m->uoff[c] = m->usize;
    m->usize += m->body[c].dim * m->hinge[c].ny;
    m->moff[c] = m->msize;
    m->msize += m->body[c].dim * m->body[c].dim;
    if (m->body[c].nmodes > m->smax)
      m->smax = m->body[c].nmodes;
    if (m->body[c].dim > m->dmax)
      m->dmax = m->body[c].dim;
  }
  /* --- end effector --- */
  m->has_ee = 0;
  if (spec->has_end_effector) {
    int eb = find_spec_body(spec, spec->ee_body);
    if (eb < 0) {
      fail(err, spec, 0, "end_effector", "body '%s' does not exist", spec->ee_body);
      goto done;
    }
    m->has_ee = 1;
    m->ee_body = cidx[eb];
    m3_mulv(m->ee_offset, oR + 9 * eb, spec->ee_offset);
    v3_add(m->ee_offset, m->ee_offset, ot + 3 * eb);
  }
  for (int c = 0; c < n; c++) {
    fmb_body *b = &m->body[c];
    double tr = m3_trace(b->D0);
    for (int q = 0; q < 9; q++)
      b->J0[q] = (q % 4 == 0 ? tr : 0.0) - b->D0[q];
  }
  for (int c = 0; c < n; c++) {
    fmb_hinge *h = &m->hinge[c];
    h->d0_perm = 1;
    for (int col = 0; col < 3 && h->d0_perm; col++) {
      int nz = 0;
      for (int r = 0; r < 3; r++) {
        double v = h->D0[3 * r + col];
        if (v == 1.0 || v == -1.0) {
          h->d0_row[col] = r;
          h->d0_sign[col] = v;
          nz++;
        } else if (v != 0.0) {
          nz = 99;
        }
      }
      if (nz != 1)
        h->d0_perm = 0;
    }
  }
  m->omega_max = 0;
  for (int c = 0; c < n; c++)
    for (int k = 0; k < m->body[c].nmodes; k++)
      if (m->body[c].omega[k] > m->omega_max)
        m->omega_max = m->body[c].omega[k];
  res = m;
  m = NULL;
done:
  fmb_model_free(m);
  free(parent_h);
  free(hpar);
  free(hchi);
  free(owner);
  free(oR);
  free(ot);
  free(order);
  free(cidx);
  return res;
}
