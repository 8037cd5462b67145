/* Compiler stage 6, geoms: the body geometry of the spec (URDF <visual> and <collision>, a
 * model file's geometry: lists) in the frame of the compiled body that carries it, and a
 * display box for each rigid body without geometry. A shape
 * at (pos, R) in spec body i's frame, with i's frame at (oR, ot) in its owner's (welds), is at
 * (oR pos + ot, oR R) in the owner's: a shape on a body welded to B0 stays on B0 in the
 * inertial frame. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compiler/compile_internal.h"
#include "util/suggest.h"
#include "util/sym3_eigen.h"
#include "util/vec3.h"

static const char *body_next(int i, void *spec) {
  const fmb_model_spec *s = spec;
  return i < s->n_bodies ? s->bodies[i].name : NULL;
}

/* Geom g of the spec on compiled body *cb (-1: B0), its pose in that body's frame. */
static fmb_status place_geom(fmbi_compile *c, const fmb_geom *g, fmb_geom *out, int *cb) {
  *out = *g;
  if (strcmp(g->body, "B0") == 0) {
    *cb = -1;
    return FMB_OK;
  }
  int i = fmbi_compile_find_body(c, g->body);
  if (i < 0) {
    const char *hint = fmb_suggest(g->body, body_next, (void *)c->spec);
    return fmb_errorf(c->err, FMB_ERR_INPUT, g->file[0] ? g->file : c->spec->file, g->line, g->name,
                      "geometry on body '%s', which does not exist%s%s%s", g->body,
                      hint ? " (did you mean '" : "", hint ? hint : "", hint ? "'?)" : "");
  }
  const double *R = c->oR + 9 * i;
  m3_mulv(out->pos, R, g->pos);
  v3_add(out->pos, out->pos, c->ot + 3 * i);
  m3_mul(out->R, R, g->R);
  *cb = c->cidx[i];
  snprintf(out->body, sizeof out->body, "%s", *cb < 0 ? "B0" : c->m->body[*cb].name);
  return FMB_OK;
}

/* The display box of rigid spec body i: the uniform box of its mass m with its principal
 * moments I1..I3 (about its centroid), I1 = m (b^2 + c^2) / 12 and so on, hence
 * a^2 = 6 (I2 + I3 - I1) / m; placed at the centroid along the principal axes, then moved
 * into the owner's frame like a geom. */
static fmb_status equiv_box(fmbi_compile *c, int i, fmb_geom *out, int *cb) {
  const fmb_body_spec *b = &c->spec->bodies[i];
  fmb_geom g;
  memset(&g, 0, sizeof g);
  snprintf(g.name, sizeof g.name, "%s", b->name);
  snprintf(g.body, sizeof g.body, "%s", b->name);
  g.kind = FMB_GEOM_BOX;
  double ev[3];
  fmbi_sym3_eigen(b->inertia, g.R, ev); /* principal axes: a diagonal inertia keeps R = E */
  for (int k = 0; k < 3; k++) {
    double e2 = 6.0 * (ev[(k + 1) % 3] + ev[(k + 2) % 3] - ev[k]) / b->mass;
    g.size[k] = e2 > 0 ? sqrt(e2) : 0.0;
  }
  v3_copy(g.pos, b->com);
  snprintf(g.file, sizeof g.file, "%s", fmbi_compile_src_file(c, b->src));
  g.line = b->line;
  return place_geom(c, &g, out, cb);
}

/* 1 if rigid spec body i, with mass, takes a display box: no shape of the spec is on it (has[i]) */
static int takes_box(const fmb_model_spec *s, const unsigned char *has, int i) {
  return !s->bodies[i].modal && s->bodies[i].mass > 0 && !has[i];
}

static fmb_status equiv_boxes(fmbi_compile *c) {
  const fmb_model_spec *s = c->spec;
  fmb_model *m = c->m;
  unsigned char *has = calloc((size_t)(s->n_bodies > 0 ? s->n_bodies : 1), 1);
  if (!has)
    return fmbi_compile_nomem(c);
  for (int k = 0; k < s->n_geoms; k++) {
    int i = fmbi_compile_find_body(c, s->geoms[k].body);
    if (i >= 0)
      has[i] = 1;
  }
  m->nebox = 0;
  for (int i = 0; i < s->n_bodies; i++)
    m->nebox += takes_box(s, has, i);
  fmb_status st = fmbi_compile_alloc(c, FMB_MODEL_EBOXES);
  for (int i = 0, k = 0; !st && i < s->n_bodies; i++)
    if (takes_box(s, has, i) && !(st = equiv_box(c, i, &m->ebox[k], &m->ebox_body[k])))
      k++;
  free(has);
  return st;
}

fmb_status fmbi_compile_geoms(fmbi_compile *c) {
  const fmb_model_spec *s = c->spec;
  fmb_model *m = c->m;
  m->ngeom = 0;
  fmb_status est = equiv_boxes(c);
  if (est || s->n_geoms <= 0)
    return est;
  m->ngeom = s->n_geoms;
  fmb_status st = fmbi_compile_alloc(c, FMB_MODEL_GEOMS);
  for (int k = 0; !st && k < s->n_geoms; k++)
    st = place_geom(c, &s->geoms[k], &m->geom[k], &m->geom_body[k]);
  return st;
}
