/* A capture scenario's shapes taken from the model (docs/file_formats.md, "Capture
 * scenarios": a geometry entry {name, body, from_model: true}): the collision shapes the
 * compiled model carries on that body (fmb_model_geom with collision set, in the body frame
 * after welding; a URDF link's <collision>, a model file's geometry with collision: true)
 * become the capture's shapes, in the model's order. The mapping (flexmb's sizes are full
 * ones, the capture's halves):
 *   box of edges (a, b, c)        -> box, half = (a/2, b/2, c/2)
 *   cylinder of radius r, length L (along its z) -> cylinder, radius r, half_length L/2
 *   sphere of radius r            -> sphere, radius r
 * with the shape's pos and R as they are. A mesh has no convex shape here: it is refused. */
#include <stdio.h>
#include <string.h>

#include "capture/capture_internal.h"
#include "io/yaml_read.h"
#include "util/suggest.h"

static const char *const model_shape_keys[] = {"name", "body", "from_model", NULL};

static const char *body_next(int i, void *m) {
  return i < fmb_model_nbody(m) ? fmb_model_body_name(m, i) : NULL;
}

/* The capture shape of collision geom g. */
static void shape_of_geom(const fmb_geom *g, fmb_shape *s) {
  memset(s, 0, sizeof *s);
  if (g->kind == FMB_GEOM_BOX) {
    s->kind = FMB_SHAPE_BOX;
    for (int k = 0; k < 3; k++)
      s->half[k] = 0.5 * g->size[k];
  } else if (g->kind == FMB_GEOM_CYLINDER) {
    s->kind = FMB_SHAPE_CYLINDER;
    s->radius = g->size[0];
    s->half_length = 0.5 * g->size[1];
  } else {
    s->kind = FMB_SHAPE_SPHERE;
    s->radius = g->size[0];
  }
  memcpy(s->pos, g->pos, sizeof s->pos);
  memcpy(s->R, g->R, sizeof s->R);
}

/* Shape name: base alone for a body's only shape, base_k for the k-th of several. */
static fmb_status shape_name(const fmbi_yaml *y, int line, const char *where, const char *base,
                             int k, int count, fmb_capture_scenario *sc, char *out) {
  int len = count == 1 ? snprintf(out, FMB_NAME_MAX, "%s", base)
                       : snprintf(out, FMB_NAME_MAX, "%s_%d", base, k);
  if (len >= FMB_NAME_MAX)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "shape name '%s_%d' is too long", base, k);
  for (int i = 0; i < sc->n_shapes; i++)
    if (!strcmp(sc->shapes[i].name, out))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "shape name '%s' is used twice", out);
  return FMB_OK;
}

/* The collision geoms of body b (-1: B0) appended to sc's shapes. */
static fmb_status append_shapes(const fmbi_yaml *y, int line, const char *where, const char *base,
                                const char *body, int b, fmb_capture_scenario *sc) {
  const fmb_model *m = sc->model;
  int count = 0, visual = 0;
  for (int k = 0; k < fmb_model_ngeom(m); k++)
    if (fmb_model_geom_body(m, k) == b)
      count += fmb_model_geom(m, k)->collision, visual += !fmb_model_geom(m, k)->collision;
  if (!count)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                          "body %s has no collision geometry in the model (%d visual shapes): "
                          "write its shapes here",
                          body, visual);
  for (int k = 0, i = 0; k < fmb_model_ngeom(m); k++) {
    const fmb_geom *g = fmb_model_geom(m, k);
    if (fmb_model_geom_body(m, k) != b || !g->collision)
      continue;
    if (g->kind == FMB_GEOM_MESH)
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                            "body %s: its collision shape at %s:%d is a mesh (%s), which the "
                            "contact cannot take (boxes, cylinders and spheres): write a convex "
                            "shape for it here (a hull of its points, a box, a capsule)",
                            body, g->file, g->line, g->mesh);
    if (sc->n_shapes == CAP_MAX_SHAPES)
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "", "at most %d shapes", CAP_MAX_SHAPES);
    fmb_shape *s = &sc->shapes[sc->n_shapes];
    char name[FMB_NAME_MAX];
    fmb_status st = shape_name(y, line, where, base, i++, count, sc, name);
    if (st)
      return st;
    shape_of_geom(g, s);
    memcpy(s->name, name, sizeof s->name);
    snprintf(sc->shape_body[sc->n_shapes], FMB_NAME_MAX, "%s", body);
    fmb_error e2;
    if (fmb_shape_validate(s, &e2) != FMB_OK)
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s (from %s:%d): %s", s->name, g->file,
                            g->line, e2.msg);
    sc->n_shapes++;
  }
  return FMB_OK;
}

fmb_status fmbi_capture_model_shapes(const fmbi_yaml *y, struct fy_node *n, int line,
                                     const char *where, fmb_capture_scenario *sc) {
  char base[FMB_NAME_MAX], body[FMB_NAME_MAX];
  int fl, on = 0;
  struct fy_node *v;
  fmb_status st;
  line = fmbi_yaml_line(n, line);
  if ((st = fmbi_yaml_check_keys(y, n, line, where, model_shape_keys)) ||
      (st = fmbi_yaml_require(y, n, line, where, "name", &v, &fl)) ||
      (st = fmbi_yaml_string(y, v, fl, where, "name", base, sizeof base)) ||
      (st = fmbi_yaml_require(y, n, line, where, "body", &v, &fl)) ||
      (st = fmbi_yaml_string(y, v, fl, where, "body", body, sizeof body)) ||
      (st = fmbi_yaml_require(y, n, line, where, "from_model", &v, &fl)) ||
      (st = fmbi_yaml_bool(y, v, fl, where, "from_model", &on)))
    return st;
  if (!on)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, fl, where,
                          "from_model must be true (leave it out for a shape written here)");
  int b = fmbi_capture_body_or_b0(sc->model, body);
  if (b < 0 && strcmp(body, "B0")) {
    const char *c = fmb_suggest(body, body_next, (void *)sc->model);
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "no body '%s' in the model%s%s%s", body,
                          c ? " (did you mean '" : "", c ? c : "", c ? "'?)" : "");
  }
  return append_shapes(y, line, where, base, body, b, sc);
}
