/* Compiler stage 6, geoms: the body geometry of the spec (URDF <visual> and <collision>, a
 * model file's geometry: lists) in the frame of the compiled body that carries it. A shape
 * at (pos, R) in spec body i's frame, with i's frame at (oR, ot) in its owner's (welds), is at
 * (oR pos + ot, oR R) in the owner's: a shape on a body welded to B0 stays on B0 in the
 * inertial frame. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compiler/compile_internal.h"
#include "util/suggest.h"
#include "util/vec3.h"

static const char *body_next(int i, void *spec) {
  const fmb_model_spec *s = spec;
  return i < s->n_bodies ? s->bodies[i].name : NULL;
}

/* Geom g of the spec on compiled body *cb (-1: B0), its pose in that body's frame. */
static fmb_status place_geom(fmb_compile *c, const fmb_geom *g, fmb_geom *out, int *cb) {
  *out = *g;
  if (strcmp(g->body, "B0") == 0) {
    *cb = -1;
    return FMB_OK;
  }
  int i = fmb_compile_find_body(c->spec, g->body);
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

fmb_status fmb_compile_geoms(fmb_compile *c) {
  const fmb_model_spec *s = c->spec;
  fmb_model *m = c->m;
  m->ngeom = 0;
  if (s->n_geoms <= 0)
    return FMB_OK;
  m->geom = malloc(sizeof *m->geom * (size_t)s->n_geoms);
  m->geom_body = malloc(sizeof *m->geom_body * (size_t)s->n_geoms);
  if (!m->geom || !m->geom_body)
    return fmb_compile_nomem(c);
  for (int k = 0; k < s->n_geoms; k++) {
    fmb_status st = place_geom(c, &s->geoms[k], &m->geom[k], &m->geom_body[k]);
    if (st)
      return st;
    m->ngeom = k + 1;
  }
  return FMB_OK;
}
