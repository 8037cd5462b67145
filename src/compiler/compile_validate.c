/* Compiler stage 1, validate: every judgement of a model description, in one place. The
 * loaders only parse and locate (fmb_body_spec.line and the field lines); what a value means
 * (masses, inertia, rotations, topology, names, modal data) is judged here, so a spec built
 * in C gets the same checks and messages as one read from a file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compiler/compile_internal.h"
#include "util/bounds.h"
#include "util/suggest.h"
#include "util/vec3.h"

/* the line of a field, or of its entry when the field has none */
static int at(int field_line, int line) {
  return field_line > 0 ? field_line : line;
}

/* " (did you mean 'B10'?)" for the body of the spec closest to name, else "" */
static const char *body_next(int i, void *spec) {
  const fmb_model_spec *s = spec;
  return i < s->n_bodies ? s->bodies[i].name : NULL;
}
static const char *body_hint(const fmb_model_spec *s, const char *name, char *buf, size_t n) {
  const char *c = fmb_suggest(name, body_next, (void *)s);
  snprintf(buf, n, c ? " (did you mean '%s'?)" : "%s", c ? c : "");
  return buf;
}

/* where the first of two alike names is: "" in the same file (then "line N"), else its file */
static const char *first_file(const fmbi_compile *c, int src, int first_src) {
  return src == first_src ? "" : fmbi_compile_src_file(c, first_src);
}

static fmb_status check_names(fmbi_compile *c) {
  const fmb_model_spec *s = c->spec;
  for (int i = 0; i < c->nb; i++) {
    const fmb_body_spec *b = &s->bodies[i];
    if (b->name[0] == '\0')
      return fmbi_compile_fail_src(c, b->src, b->line, "bodies", "body %d has no name", i + 1);
    if (strcmp(b->name, "B0") == 0)
      return fmbi_compile_fail_src(
          c, b->src, b->line, b->name,
          "B0 is reserved for the inertial frame; choose another body name");
    int k = fmbi_names_add(&c->bodies, b->name, i);
    if (k == -2)
      return fmbi_compile_nomem(c);
    if (k >= 0)
      return fmbi_compile_fail_src(c, b->src, b->line, b->name,
                                   "body name %s is used twice (first at %s%s%d)", b->name,
                                   first_file(c, b->src, s->bodies[k].src),
                                   b->src == s->bodies[k].src ? "line " : ":", s->bodies[k].line);
  }
  for (int j = 0; j < c->nh; j++) {
    const fmb_hinge_spec *h = &s->hinges[j];
    int k = fmbi_names_add(&c->hinges, h->name, j);
    if (k == -2)
      return fmbi_compile_nomem(c);
    if (k >= 0)
      return fmbi_compile_fail_src(c, h->src, h->line, h->name,
                                   "hinge name %s is used twice (first at %s%s%d)", h->name,
                                   first_file(c, h->src, s->hinges[k].src),
                                   h->src == s->hinges[k].src ? "line " : ":", s->hinges[k].line);
  }
  return FMB_OK;
}

/* D0 must be a proper rotation (conventions §3: D_j0 of eq. 25). */
static fmb_status check_rotation(fmbi_compile *c, const fmb_hinge_spec *h) {
  const double *D = h->D0;
  double worst = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double g = D[3 * i] * D[3 * j] + D[3 * i + 1] * D[3 * j + 1] + D[3 * i + 2] * D[3 * j + 2];
      worst = fmax(worst, fabs(g - (i == j ? 1.0 : 0.0)));
    }
  double det = D[0] * (D[4] * D[8] - D[5] * D[7]) - D[1] * (D[3] * D[8] - D[5] * D[6]) +
               D[2] * (D[3] * D[7] - D[4] * D[6]);
  if (!(worst <= 1e-9) || !(fabs(det - 1.0) < 1e-9))
    return fmbi_compile_fail_src(c, h->src, at(h->D0_line, h->line), h->name,
                                 "D0 must be a rotation matrix (orthonormal, det = +1); "
                                 "max |D D^T - I| = %.3g, det = %.6g",
                                 worst, det);
  return FMB_OK;
}

/* A weld joins two rigid bodies into one composite (conventions §3), or a rigid body to B0
 * (it is then part of the inertial frame). */
static fmb_status check_fixed(fmbi_compile *c, int j) {
  const fmb_model_spec *s = c->spec;
  const fmb_hinge_spec *h = &s->hinges[j];
  if (s->bodies[c->hchi[j]].modal)
    return fmbi_compile_fail_src(c, h->src, h->line, h->name, "flexible body '%s' cannot be welded",
                                 h->child);
  if (c->hpar[j] >= 0 && s->bodies[c->hpar[j]].modal) {
    const fmb_body_spec *b = &s->bodies[c->hchi[j]];
    return fmbi_compile_fail_src(c, b->src, b->line, b->name, "cannot weld to flexible body '%s'",
                                 h->parent);
  }
  return FMB_OK;
}

/* The joint properties (conventions §3): a revolute or prismatic hinge's axis is finite and not
 * zero (all zero: the child's z axis), its damping finite and >= 0, its limits ordered, its
 * effort and velocity limit >= 0; a free or fixed hinge has none of them. */
static fmb_status check_joint(fmbi_compile *c, const fmb_hinge_spec *h) {
  int one_dof = h->type == FMB_HINGE_REVOLUTE || h->type == FMB_HINGE_PRISMATIC;
  int al = at(h->axis_line, h->line), any = 0;
  for (int k = 0; k < 3; k++)
    any |= h->axis[k] != 0.0;
  if (!fmbi_compile_finite(h->axis, 3))
    return fmbi_compile_fail_src(c, h->src, al, h->name, "axis must be finite");
  if (!one_dof &&
      (any || h->damping != 0.0 || h->has_limits || h->effort != 0.0 || h->velocity != 0.0))
    return fmbi_compile_fail_src(c, h->src, any ? al : h->line, h->name,
                                 "axis, damping, limits, effort and velocity are for revolute and "
                                 "prismatic "
                                 "hinges, not a %s one",
                                 h->type == FMB_HINGE_FREE ? "free" : "fixed");
  if (h->axis_line > 0 && !any)
    return fmbi_compile_fail_src(c, h->src, al, h->name,
                                 "axis must not be zero (a unit vector, child frame)");
  if (!isfinite(h->damping) || !(h->damping >= 0.0))
    return fmbi_compile_fail_src(c, h->src, at(h->damping_line, h->line), h->name,
                                 "damping must be finite and >= 0, got %.17g", h->damping);
  int ll = at(h->limits_line, h->line);
  if (h->has_limits && (!isfinite(h->lower) || !isfinite(h->upper) || !(h->lower <= h->upper)))
    return fmbi_compile_fail_src(c, h->src, ll, h->name,
                                 "limits need finite lower <= upper, got lower %.17g, upper %.17g",
                                 h->lower, h->upper);
  if (!isfinite(h->effort) || !(h->effort >= 0.0))
    return fmbi_compile_fail_src(c, h->src, ll, h->name,
                                 "effort must be finite and >= 0, got %.17g", h->effort);
  if (!isfinite(h->velocity) || !(h->velocity >= 0.0))
    return fmbi_compile_fail_src(c, h->src, ll, h->name,
                                 "velocity must be finite and >= 0, got %.17g", h->velocity);
  return FMB_OK;
}

/* A prismatic hinge carries a rigid child or a flexible one whose modes leave the hinge point
 * in place (root-clamped): the hinge-point deformation terms of eq. 55-73 are written for a
 * revolute hinge only (hinges.c). */
static fmb_status check_prismatic(fmbi_compile *c, int j) {
  const fmb_hinge_spec *h = &c->spec->hinges[j];
  const fmb_modal *md = c->spec->bodies[c->hchi[j]].modal;
  int moves = 0;
  for (int i = 0; md && i < 3 * md->n_modes; i++)
    moves |= (md->phi_t && md->phi_t[i] != 0.0) || (md->phi_r && md->phi_r[i] != 0.0);
  if (moves)
    return fmbi_compile_fail_src(c, h->src, h->line, h->name,
                                 "a prismatic hinge needs a flexible child whose modes leave the "
                                 "hinge point in place (phi_t = phi_r = 0, modes clamped at the "
                                 "root); the modes of '%s' move it",
                                 h->child);
  return FMB_OK;
}

/* Hinge j: its ends exist, its child has no other parent, its geometry is sound. */
static fmb_status check_hinge(fmbi_compile *c, int j) {
  const fmb_model_spec *s = c->spec;
  const fmb_hinge_spec *h = &s->hinges[j];
  char hint[FMB_NAME_MAX + 32];
  c->hpar[j] = strcmp(h->parent, "B0") == 0 ? -1 : fmbi_compile_find_body(c, h->parent);
  if (c->hpar[j] == -1 && strcmp(h->parent, "B0") != 0)
    return fmbi_compile_fail_src(c, h->src, h->line, h->name, "parent body '%s' does not exist%s",
                                 h->parent, body_hint(s, h->parent, hint, sizeof hint));
  c->hchi[j] = fmbi_compile_find_body(c, h->child);
  if (c->hchi[j] < 0)
    return fmbi_compile_fail_src(
        c, h->src, h->line, h->name, "child body '%s' does not exist%s", h->child,
        strcmp(h->child, "B0") == 0 ? " (B0 is the inertial frame)"
                                    : body_hint(s, h->child, hint, sizeof hint));
  if (c->hpar[j] == c->hchi[j])
    return fmbi_compile_fail_src(c, h->src, h->line, h->name, "hinge connects body '%s' to itself",
                                 h->child);
  int other = c->parent_h[c->hchi[j]];
  if (other >= 0)
    return fmbi_compile_fail_src(
        c, h->src, h->line, h->name,
        "body '%s' has two parents: hinge '%s' already connects it to '%s'", h->child,
        s->hinges[other].name, s->hinges[other].parent);
  c->parent_h[c->hchi[j]] = j;
  if (!fmbi_compile_finite(h->D0, 9) || !fmbi_compile_finite(h->p, 3) ||
      !fmbi_compile_finite(h->a, 3))
    return fmbi_compile_fail_src(c, h->src, h->line, h->name, "D0, p and a must be finite");
  fmb_status st =
      fmbi_compile_check_bound(c, h->src, h->line, h->name, "p", h->p, 3, FMB_BOUND_LENGTH, "m");
  if (!st)
    st = fmbi_compile_check_bound(c, h->src, h->line, h->name, "a", h->a, 3, FMB_BOUND_LENGTH, "m");
  if (!st)
    st = check_rotation(c, h);
  if (st)
    return st;
  if (h->type != FMB_HINGE_FREE && h->type != FMB_HINGE_FIXED && h->type != FMB_HINGE_REVOLUTE &&
      h->type != FMB_HINGE_PRISMATIC)
    return fmbi_compile_fail_src(c, h->src, h->line, h->name, "unknown hinge type");
  if ((st = check_joint(c, h)))
    return st;
  if (h->type == FMB_HINGE_FREE)
    return FMB_OK; /* its parent, once the tree is known: check_free */
  if (h->type == FMB_HINGE_FIXED)
    return check_fixed(c, j);
  if (h->type == FMB_HINGE_PRISMATIC)
    return check_prismatic(c, j);
  return FMB_OK;
}

/* Every body hangs on exactly one hinge and its parent chain reaches B0: each chain is walked
 * up only until it meets a body already known to reach B0, so the check is linear in the
 * bodies (a walk to B0 from every body was quadratic on a chain). */
static fmb_status check_tree(fmbi_compile *c) {
  const fmb_model_spec *s = c->spec;
  for (int i = 0; i < c->nb; i++)
    if (c->parent_h[i] < 0)
      return fmbi_compile_fail_src(c, s->bodies[i].src, s->bodies[i].line, s->bodies[i].name,
                                   "body is detached: no hinge has it as child");
  /* 0 not yet known, 1 reaches B0, 2 on the walk from body i, 3 does not reach B0 */
  unsigned char *state = calloc((size_t)(c->nb > 0 ? c->nb : 1), 1);
  if (!state)
    return fmbi_compile_nomem(c);
  int bad = -1;
  for (int i = 0; i < c->nb && bad < 0; i++) {
    int b = i;
    while (b >= 0 && state[b] == 0) {
      state[b] = 2;
      b = c->hpar[c->parent_h[b]];
    }
    /* B0 or a body known to reach it: the walk reaches B0; a body of this walk: a cycle */
    int reaches = b < 0 || state[b] == 1;
    for (int k = i; k >= 0 && state[k] == 2; k = c->hpar[c->parent_h[k]])
      state[k] = reaches ? 1 : 3;
    if (!reaches)
      bad = i;
  }
  free(state);
  if (bad >= 0) {
    const fmb_hinge_spec *h = &s->hinges[c->parent_h[bad]];
    return fmbi_compile_fail_src(
        c, h->src, h->line, h->name,
        "topology has a cycle through body '%s': it is not connected to B0", h->child);
  }
  return FMB_OK;
}

/* A free hinge has q = [r; Psi] of the child frame itself (eq. 15-18): its parent is B0, or a
 * body welded by fixed hinges to B0 at the identity (a URDF root link welded in place), and
 * its own D0, p and a are trivial. Walks the parent's fixed hinges as the welds stage will. */
static fmb_status check_free(fmbi_compile *c, int j) {
  const fmb_model_spec *s = c->spec;
  const fmb_hinge_spec *h = &s->hinges[j];
  int b = c->hpar[j], trivial = 1;
  while (b >= 0 && s->hinges[c->parent_h[b]].type == FMB_HINGE_FIXED) {
    const fmb_hinge_spec *w = &s->hinges[c->parent_h[b]];
    for (int k = 0; k < 9; k++)
      trivial &= w->D0[k] == (k % 4 == 0 ? 1.0 : 0.0);
    for (int k = 0; k < 3; k++)
      trivial &= w->p[k] == 0.0 && w->a[k] == 0.0;
    b = c->hpar[c->parent_h[b]];
  }
  if (b >= 0)
    return fmbi_compile_fail_src(c, h->src, h->line, h->name,
                                 "a free hinge must have parent B0 or a body welded to B0 (got "
                                 "'%s')",
                                 h->parent);
  for (int k = 0; k < 9; k++)
    trivial &= h->D0[k] == (k % 4 == 0 ? 1.0 : 0.0);
  for (int k = 0; k < 3; k++)
    trivial &= h->p[k] == 0.0 && h->a[k] == 0.0;
  if (!trivial)
    return fmbi_compile_fail_src(c, h->src, h->line, h->name,
                                 "a free hinge has q = [r; Psi] of the child frame itself: D0 must "
                                 "be E and p, a zero%s",
                                 c->hpar[j] >= 0 ? ", and its parent welded to B0 at the origin "
                                                   "with no rotation"
                                                 : "");
  return FMB_OK;
}

/* The name of coordinate k of hinge j: its own q names, then its child's modal a names. */
static const char *coord_name(const fmbi_compile *c, int j, int k, char *buf) {
  const fmb_hinge_spec *h = &c->spec->hinges[j];
  int nq = fmbi_compile_hinge_nq(h->type);
  if (k < nq)
    return h->coord[k];
  fmbi_compile_modal_coord_name(buf, FMB_NAME_MAX, h->child, k - nq);
  return buf;
}

static int hinge_ny(const fmbi_compile *c, int j) {
  const fmb_modal *md = c->spec->bodies[c->hchi[j]].modal;
  return fmbi_compile_hinge_nq(c->spec->hinges[j].type) + (md ? md->n_modes : 0);
}

/* Coordinate names (eq. 23's y, the scenario files' and the CSV columns' names) are given
 * and unique, the generated modal ones included. */
static fmb_status check_coords(fmbi_compile *c) {
  const fmb_model_spec *s = c->spec;
  for (int j = 0; j < c->nh; j++) {
    const fmb_hinge_spec *h = &s->hinges[j];
    for (int k = 0; k < fmbi_compile_hinge_nq(h->type); k++) {
      if (h->coord[k][0] == '\0')
        return fmbi_compile_fail_src(c, h->src, h->line, h->name, "coordinate %d has no name",
                                     k + 1);
      /* the output columns add "tau_" (revolute, prismatic) or "dd" (accelerations) to it */
      int one_dof = h->type == FMB_HINGE_REVOLUTE || h->type == FMB_HINGE_PRISMATIC;
      size_t max = one_dof ? FMB_NAME_MAX - 6 : FMB_NAME_MAX - 3;
      if (strlen(h->coord[k]) > max)
        return fmbi_compile_fail_src(
            c, h->src, h->line, h->name,
            "coordinate name '%s' has %zu characters: at most %zu, so that "
            "its output columns (%s) keep the whole name",
            h->coord[k], strlen(h->coord[k]), max,
            one_dof ? "d<name>, tau_<name>" : "d<name>, dd<name>");
    }
  }
  /* each name once: a table of the names to their hinges, the generated modal names kept in
   * gen (the table holds pointers) */
  size_t ngen = 0;
  for (int j = 0; j < c->nh; j++)
    ngen += (size_t)(hinge_ny(c, j) - fmbi_compile_hinge_nq(s->hinges[j].type));
  fmbi_name_buf *gen = malloc(sizeof *gen * (ngen > 0 ? ngen : 1));
  fmbi_names seen = {0};
  fmb_status st =
      gen && !fmbi_names_init(&seen, c->nh + (int)ngen) ? FMB_OK : fmbi_compile_nomem(c);
  size_t g = 0;
  for (int j = 0; !st && j < c->nh; j++)
    for (int k = 0; !st && k < hinge_ny(c, j); k++) {
      const char *name = coord_name(c, j, k, gen[g < ngen ? g : 0]);
      if (k >= fmbi_compile_hinge_nq(s->hinges[j].type)) {
        g++;
        if (strlen(name) > FMB_NAME_MAX - 3) {
          const fmb_body_spec *b = &s->bodies[c->hchi[j]];
          st = fmbi_compile_fail_src(c, b->src, b->line, b->name,
                                     "body name '%s' is too long for the names of its modal "
                                     "coordinates (a<name>_<k>, at most %d characters with 'dd' "
                                     "before them in the output columns)",
                                     b->name, FMB_NAME_MAX - 3);
          break;
        }
      }
      int i = fmbi_names_add(&seen, name, j);
      if (i == -2)
        st = fmbi_compile_nomem(c);
      else if (i >= 0)
        st = fmbi_compile_fail_src(c, s->hinges[j].src, s->hinges[j].line, s->hinges[j].name,
                                   "coordinate name %s is used twice (also by hinge %s)", name,
                                   s->hinges[i].name);
    }
  fmbi_names_free(&seen);
  free(gen);
  return st;
}

fmb_status fmbi_compile_validate(fmbi_compile *c) {
  const fmb_model_spec *s = c->spec;
  fmb_status st;
  if (c->nb < 1)
    return fmbi_compile_fail(c, 0, "bodies", "a model needs at least one body");
  /* the bound of every model, at the first body beyond it (the URDF reader refuses a file of
   * more links before it builds its document) */
  if (c->nb > FMB_BOUND_BODIES) {
    const fmb_body_spec *b = &s->bodies[FMB_BOUND_BODIES];
    return fmbi_compile_fail_src(c, b->src, b->line, b->name,
                                 "the model has %d bodies: flexmb takes at most %d bodies in a "
                                 "model",
                                 c->nb, FMB_BOUND_BODIES);
  }
  if ((st = check_names(c)))
    return st;
  for (int j = 0; j < c->nh; j++)
    if ((st = check_hinge(c, j)))
      return st;
  if ((st = check_tree(c)))
    return st;
  for (int j = 0; j < c->nh; j++)
    if (s->hinges[j].type == FMB_HINGE_FREE && (st = check_free(c, j)))
      return st;
  for (int i = 0; i < c->nb; i++) {
    const fmb_body_spec *b = &s->bodies[i];
    if ((st = b->modal ? fmbi_compile_check_flexible(c, i) : fmbi_compile_check_rigid(c, i)))
      return st;
  }
  if ((st = check_coords(c)))
    return st;
  if (s->has_end_effector) {
    char hint[FMB_NAME_MAX + 32];
    if (fmbi_compile_find_body(c, s->ee_body) < 0)
      return fmbi_compile_fail(c, s->ee_line, "end_effector", "body '%s' does not exist%s",
                               s->ee_body, body_hint(s, s->ee_body, hint, sizeof hint));
    if ((st = fmbi_compile_check_bound(c, 0, s->ee_line, "end_effector", "offset", s->ee_offset, 3,
                                       FMB_BOUND_LENGTH, "m")))
      return st;
  }
  return FMB_OK;
}

fmb_status fmbi_compile_validate_welded(fmbi_compile *c) {
  const fmb_model_spec *s = c->spec;
  int moving = 0;
  for (int i = 0; i < c->nb; i++)
    moving += c->owner[i] == i;
  if (!moving)
    return fmbi_compile_fail(c, 0, "bodies",
                             "every body is welded to B0 (fixed hinges): a model needs at least "
                             "one moving body");
  int eb = s->has_end_effector ? fmbi_compile_find_body(c, s->ee_body) : -1;
  if (eb >= 0 && c->owner[eb] < 0)
    return fmbi_compile_fail(c, s->ee_line, "end_effector",
                             "body '%s' is welded to B0 (fixed hinges): the end effector must be "
                             "on a moving body",
                             s->ee_body);
  return FMB_OK;
}
