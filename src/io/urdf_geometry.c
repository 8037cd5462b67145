/* A URDF link's <visual> and <collision> shapes as body geometry (fmb_geom, in the link
 * frame): <origin> gives pos and R, <geometry> one of <box size>, <cylinder radius length>,
 * <sphere radius>, <mesh filename scale> (the file name kept as written, package://...
 * included; the scale kept for display). A visual's <material> gives the colour: its own
 * <color rgba>, or that of the robot-level <material> of the same name. */
#include <stdlib.h>
#include <string.h>

#include "io/urdf_internal.h"
#include "util/errors.h"

static const char *const none[] = {NULL};

/* <geometry>: exactly one shape. *empty = 1 for a shape with a zero dimension (a placeholder
 * some files carry: it is skipped with a warning); a negative dimension is an error. */
static fmb_status read_shape(urdf_ctx *c, xmlNodePtr geo, const char *where, fmb_geom *g,
                             int *empty) {
  static const char *const shapes[] = {"box", "cylinder", "sphere", "mesh", NULL};
  fmb_status st = urdf_check_children(c, geo, where, shapes, none);
  xmlNodePtr s = NULL;
  for (xmlNodePtr k = geo->children; !st && k; k = k->next)
    if (k->type == XML_ELEMENT_NODE) {
      if (s)
        return urdf_fail(c, k, where, "<geometry> holds one shape, a second one is <%s>",
                         (const char *)k->name);
      s = k;
    }
  if (st)
    return st;
  if (!s)
    return urdf_fail(c, geo, where, "<geometry> holds no shape (box, cylinder, sphere, mesh)");
  if ((st = urdf_check_children(c, s, where, none, none)))
    return st;
  g->line = urdf_line(s);
  if (urdf_is(s, "box")) {
    g->kind = FMB_GEOM_BOX;
    st = urdf_numbers(c, s, "size", 3, g->size, NULL, where);
  } else if (urdf_is(s, "cylinder")) {
    g->kind = FMB_GEOM_CYLINDER;
    if (!(st = urdf_numbers(c, s, "radius", 1, &g->size[0], NULL, where)))
      st = urdf_numbers(c, s, "length", 1, &g->size[1], NULL, where);
  } else if (urdf_is(s, "sphere")) {
    g->kind = FMB_GEOM_SPHERE;
    st = urdf_numbers(c, s, "radius", 1, &g->size[0], NULL, where);
  } else {
    g->kind = FMB_GEOM_MESH;
    g->size[0] = g->size[1] = g->size[2] = 1;
    xmlChar *f = xmlGetNoNsProp(s, (const xmlChar *)"filename");
    if (!f)
      return urdf_fail(c, s, where, "<mesh> needs the attribute filename");
    int too_long = strlen((const char *)f) >= sizeof g->mesh;
    if (!too_long)
      strcpy(g->mesh, (const char *)f);
    xmlFree(f);
    if (too_long)
      return urdf_fail(c, s, where, "<mesh> filename is too long (at most %d characters)",
                       (int)sizeof g->mesh - 1);
    st = urdf_numbers(c, s, "scale", 3, g->size, &(int){0}, where);
  }
  int need = g->kind == FMB_GEOM_BOX        ? 3
             : g->kind == FMB_GEOM_CYLINDER ? 2
             : g->kind == FMB_GEOM_SPHERE   ? 1
                                            : 0; /* a mesh's scale may be any number */
  *empty = 0;
  for (int k = 0; !st && k < need; k++)
    if (g->size[k] == 0)
      *empty = 1;
    else if (!(g->size[k] > 0))
      st = urdf_fail(c, s, where, "<%s>: its dimensions must be >= 0 (got %g)",
                     (const char *)s->name, g->size[k]);
  return st;
}

/* The robot-level materials by name (the first of a name, as URDF's tools take it), in a
 * table made at the first lookup: a search of <robot>'s children per visual was quadratic in
 * the links of a file whose visuals name their material. */
static fmb_status material_table(urdf_ctx *c) {
  if (c->materials_made)
    return FMB_OK;
  int n = 0;
  for (xmlNodePtr k = c->robot->children; k; k = k->next)
    n += urdf_is(k, "material");
  c->material_node = malloc(sizeof *c->material_node * (size_t)(n ? n : 1));
  c->material_name = calloc((size_t)(n ? n : 1), sizeof *c->material_name);
  if (!c->material_node || !c->material_name || fmbi_names_init(&c->materials, n))
    return fmb_errorf(c->err, FMB_ERR_NOMEM, c->file, 0, "", "out of memory");
  c->materials_made = 1;
  for (xmlNodePtr k = c->robot->children; k; k = k->next) {
    xmlChar *name = urdf_is(k, "material") ? xmlGetNoNsProp(k, (const xmlChar *)"name") : NULL;
    if (!name)
      continue;
    c->material_node[c->n_materials] = k;
    c->material_name[c->n_materials] = name;
    if (fmbi_names_add(&c->materials, (const char *)name, c->n_materials++) == -2)
      return fmb_errorf(c->err, FMB_ERR_NOMEM, c->file, 0, "", "out of memory");
  }
  return FMB_OK;
}

void urdf_materials_free(urdf_ctx *c) {
  for (int i = 0; i < c->n_materials; i++)
    xmlFree(c->material_name[i]);
  free(c->material_name);
  free(c->material_node);
  fmbi_names_free(&c->materials);
  c->material_name = NULL, c->material_node = NULL;
  c->n_materials = c->materials_made = 0;
}

/* The colour of <material>: its <color rgba>, else the robot-level material named alike. */
static fmb_status read_material(urdf_ctx *c, xmlNodePtr mat, const char *where, double rgba[4],
                                int robot_level) {
  static const char *const known[] = {"color", NULL};
  static const char *const ignored[] = {"texture", NULL};
  xmlNodePtr col;
  fmb_status st = urdf_check_children(c, mat, where, known, ignored);
  if (!st)
    st = urdf_child(c, mat, "color", where, &col);
  if (st || col)
    return st ? st : urdf_numbers(c, col, "rgba", 4, rgba, NULL, where);
  if (robot_level)
    return FMB_OK;
  xmlChar *name = xmlGetNoNsProp(mat, (const xmlChar *)"name");
  int k =
      name && !(st = material_table(c)) ? fmbi_names_find(&c->materials, (const char *)name) : -1;
  xmlFree(name);
  if (k >= 0)
    st = read_material(c, c->material_node[k], where, rgba, 1);
  return st;
}

/* One <visual> or <collision> of the link into a new geom of the spec. */
static fmb_status read_geom(urdf_ctx *c, xmlNodePtr v, const char *where, const char *body) {
  static const char *const vknown[] = {"origin", "geometry", "material", NULL};
  static const char *const cknown[] = {"origin", "geometry", NULL};
  fmb_model_spec *sp = c->spec;
  int collision = urdf_is(v, "collision");
  xmlNodePtr geo, mat = NULL;
  fmb_status st = urdf_check_children(c, v, where, collision ? cknown : vknown, none);
  if (!st)
    st = urdf_child(c, v, "geometry", where, &geo);
  if (!st && !collision)
    st = urdf_child(c, v, "material", where, &mat);
  if (st)
    return st;
  if (!geo)
    return urdf_fail(c, v, where, "<%s> needs a <geometry>", (const char *)v->name);
  if (sp->n_geoms >= c->geom_cap) { /* the room urdf_read.c reserved for the file's shapes */
    fmb_geom *l = realloc(sp->geoms, sizeof *l * (size_t)(sp->n_geoms + 1));
    if (!l)
      return fmb_errorf(c->err, FMB_ERR_NOMEM, c->file, urdf_line(v), where, "out of memory");
    sp->geoms = l;
    c->geom_cap = sp->n_geoms + 1;
  }
  fmb_geom *g = &sp->geoms[sp->n_geoms];
  memset(g, 0, sizeof *g);
  snprintf(g->body, sizeof g->body, "%s", body);
  snprintf(g->file, sizeof g->file, "%s", c->file);
  g->collision = collision;
  xmlChar *name = xmlGetNoNsProp(v, (const xmlChar *)"name");
  if (name)
    snprintf(g->name, sizeof g->name, "%s", (const char *)name);
  xmlFree(name);
  int empty = 0;
  if ((st = urdf_origin(c, v, where, g->pos, g->R)) ||
      (st = read_shape(c, geo, where, g, &empty)) ||
      (mat && (st = read_material(c, mat, where, g->rgba, 0))))
    return st;
  if (empty) {
    urdf_warn(c, g->line, where, "a <%s> shape of zero size is skipped", (const char *)v->name);
    return FMB_OK;
  }
  sp->n_geoms++;
  return FMB_OK;
}

fmb_status urdf_link_geoms(urdf_ctx *c, xmlNodePtr link, const char *where, const char *body) {
  for (xmlNodePtr k = link->children; k; k = k->next)
    if (urdf_is(k, "visual") || urdf_is(k, "collision")) {
      fmb_status st = read_geom(c, k, where, body);
      if (st)
        return st;
    }
  return FMB_OK;
}
