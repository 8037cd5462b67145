/* The URDF reader's XML helpers (urdf_internal.h): located failures, numbers in attributes,
 * single children, <origin>, the children an element may have, URDF's rpy, warnings. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/urdf_internal.h"
#include "util/errors.h"
#include "util/suggest.h"
#include "util/vec3.h"

int urdf_line(xmlNodePtr node) {
  long l = node ? xmlGetLineNo(node) : 0;
  return l > 0 && l < 2147483647L ? (int)l : 0;
}

fmb_status urdf_fail(urdf_ctx *c, xmlNodePtr node, const char *where, const char *fmt, ...) {
  char msg[sizeof c->err->msg];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return fmb_errorf(c->err, FMB_ERR_INPUT, c->file, urdf_line(node), where, "%s", msg);
}

void fmbi_spec_warn(fmb_model_spec *spec, const char *file, int line, const char *where,
                    const char *fmt, ...) {
  /* grown to 4, 8, 16, ... at those counts (the list's capacity is the next power of two),
   * so that n warnings cost O(n), not a copy of the list each */
  int n = spec->n_warnings;
  fmb_error *l = spec->warnings;
  if (n == 0 || (n >= 4 && (n & (n - 1)) == 0)) {
    l = realloc(l, sizeof *l * (size_t)(n ? 2 * n : 4));
    if (!l)
      return;
    spec->warnings = l;
  }
  fmb_error *w = &l[spec->n_warnings++];
  fmb_errorf(w, FMB_OK, file, line, where, "%s", "");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(w->msg, sizeof w->msg, fmt, ap);
  va_end(ap);
}

void urdf_warn(urdf_ctx *c, int line, const char *where, const char *fmt, ...) {
  if (c->n_warned >= URDF_WARN_MAX) {
    if (!c->n_unsaid++)
      c->unsaid_line = line;
    return;
  }
  char msg[sizeof c->err->msg];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  c->n_warned++;
  fmbi_spec_warn(c->spec, c->file, line, where, "%s", msg);
}

int urdf_is(xmlNodePtr node, const char *name) {
  return node && node->type == XML_ELEMENT_NODE && !node->ns &&
         strcmp((const char *)node->name, name) == 0;
}

fmb_status urdf_numbers(urdf_ctx *c, xmlNodePtr node, const char *attr, int n, double *out,
                        int *present, const char *where) {
  xmlChar *v = xmlGetNoNsProp(node, (const xmlChar *)attr);
  if (present)
    *present = v != NULL;
  if (!v)
    return present ? FMB_OK
                   : urdf_fail(c, node, where, "<%s> needs the attribute %s (%d number%s)",
                               (const char *)node->name, attr, n, n > 1 ? "s" : "");
  double tmp[4];
  const char *s = (const char *)v;
  char *end;
  int k = 0, bad = 0;
  while (*s && !bad) {
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r')
      s++;
    if (!*s)
      break;
    double x = strtod(s, &end);
    if (end == s || !isfinite(x) || (*end && !strchr(" \t\n\r", *end)) || k >= n || k >= 4)
      bad = 1;
    else
      tmp[k++] = x, s = end;
  }
  fmb_status st = FMB_OK;
  if (bad || k != n)
    st = urdf_fail(c, node, where, "<%s %s=\"%.60s\">: %s must be %d finite number%s",
                   (const char *)node->name, attr, (const char *)v, attr, n, n > 1 ? "s" : "");
  else
    memcpy(out, tmp, sizeof *out * (size_t)n);
  xmlFree(v);
  return st;
}

fmb_status urdf_child(urdf_ctx *c, xmlNodePtr node, const char *name, const char *where,
                      xmlNodePtr *out) {
  *out = NULL;
  for (xmlNodePtr k = node->children; k; k = k->next)
    if (urdf_is(k, name)) {
      if (*out)
        return urdf_fail(c, k, where, "a second <%s> in <%s> (first at line %d)", name,
                         (const char *)node->name, urdf_line(*out));
      *out = k;
    }
  return FMB_OK;
}

void fmbi_urdf_rpy(const double rpy[3], double R[9]) {
  double cr = cos(rpy[0]), sr = sin(rpy[0]), cp = cos(rpy[1]), sp = sin(rpy[1]);
  double cy = cos(rpy[2]), sy = sin(rpy[2]);
  /* Rz(yaw) Ry(pitch) Rx(roll), multiplied out */
  double M[9] = {cy * cp,
                 cy * sp * sr - sy * cr,
                 cy * sp * cr + sy * sr,
                 sy * cp,
                 sy * sp * sr + cy * cr,
                 sy * sp * cr - cy * sr,
                 -sp,
                 cp * sr,
                 cp * cr};
  memcpy(R, M, sizeof M);
}

fmb_status urdf_origin(urdf_ctx *c, xmlNodePtr node, const char *where, double xyz[3],
                       double R[9]) {
  static const char *const known[] = {NULL};
  xmlNodePtr o;
  double rpy[3] = {0, 0, 0};
  v3_set(xyz, 0, 0, 0);
  fmb_status st = urdf_child(c, node, "origin", where, &o);
  if (!st && o)
    st = urdf_check_children(c, o, where, known, known);
  if (!st && o)
    st = urdf_numbers(c, o, "xyz", 3, xyz, &(int){0}, where);
  if (!st && o)
    st = urdf_numbers(c, o, "rpy", 3, rpy, &(int){0}, where);
  fmbi_urdf_rpy(rpy, R);
  return st;
}

static int in_list(const char *name, const char *const *list) {
  for (; *list; list++)
    if (!strcmp(name, *list))
      return 1;
  return 0;
}

static int same_prefix(const char *a, const xmlNs *ns) {
  const char *b = ns && ns->prefix ? (const char *)ns->prefix : NULL;
  return a == b || (a && b && !strcmp(a, b));
}

static void count_ignored(urdf_ctx *c, xmlNodePtr k) {
  int i = 0;
  while (i < c->n_ignored && (strcmp(c->ignored[i].name, (const char *)k->name) ||
                              !same_prefix(c->ignored[i].prefix, k->ns)))
    i++;
  if (i == c->n_ignored) {
    if (i == URDF_IGNORED_MAX)
      return;
    c->ignored[i].prefix = k->ns && k->ns->prefix ? (const char *)k->ns->prefix : NULL;
    c->ignored[i].attr = 0;
    c->ignored[i].name = (const char *)k->name;
    c->ignored[i].count = 0;
    c->ignored[i].line = urdf_line(k);
    c->n_ignored++;
  }
  c->ignored[i].count++;
}

/* The attributes URDF defines for each element (the URDF XML specification). */
static const char *const *urdf_attrs(const char *element) {
  static const struct {
    const char *element;
    const char *attrs[8];
  } table[] = {{"robot", {"name", "version"}},
               {"link", {"name", "type"}},
               {"joint", {"name", "type"}},
               {"origin", {"xyz", "rpy"}},
               {"axis", {"xyz"}},
               {"limit", {"lower", "upper", "effort", "velocity"}},
               {"dynamics", {"damping", "friction"}},
               {"inertial", {NULL}},
               {"mass", {"value"}},
               {"inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}},
               {"visual", {"name"}},
               {"collision", {"name"}},
               {"geometry", {NULL}},
               {"box", {"size"}},
               {"cylinder", {"radius", "length"}},
               {"sphere", {"radius"}},
               {"mesh", {"filename", "scale"}},
               {"material", {"name"}}};
  for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
    if (!strcmp(element, table[i].element))
      return table[i].attrs;
  return NULL;
}

static void count_attr(urdf_ctx *c, xmlNodePtr node, xmlAttrPtr a) {
  int i = 0;
  while (i < c->n_ignored &&
         (!c->ignored[i].attr || strcmp(c->ignored[i].name, (const char *)a->name) ||
          strcmp(c->ignored[i].prefix, (const char *)node->name)))
    i++;
  if (i == c->n_ignored) {
    if (i == URDF_IGNORED_MAX)
      return;
    c->ignored[i].prefix = (const char *)node->name;
    c->ignored[i].name = (const char *)a->name;
    c->ignored[i].attr = 1;
    c->ignored[i].count = 0;
    c->ignored[i].line = urdf_line(node);
    c->n_ignored++;
  }
  c->ignored[i].count++;
}

/* node's attributes that URDF does not define for it (namespaced ones are a tool's: counted
 * too; xacro's were refused before) go to the summary of what was read past. */
static void check_attrs(urdf_ctx *c, xmlNodePtr node) {
  const char *const *known = urdf_attrs((const char *)node->name);
  if (!known || node->ns)
    return;
  for (xmlAttrPtr a = node->properties; a; a = a->next)
    if (a->ns || !in_list((const char *)a->name, known))
      count_attr(c, node, a);
}

fmb_status urdf_check_children(urdf_ctx *c, xmlNodePtr node, const char *where,
                               const char *const *known, const char *const *ignored) {
  check_attrs(c, node);
  for (xmlNodePtr k = node->children; k; k = k->next) {
    if (k->type != XML_ELEMENT_NODE)
      continue;
    const char *name = (const char *)k->name;
    if (!k->ns && in_list(name, known))
      continue;
    if (k->ns || in_list(name, ignored)) { /* k->ns: an extension (xacro is refused before) */
      count_ignored(c, k);
      continue;
    }
    char names[256] = "";
    for (const char *const *l = known; *l; l++)
      snprintf(names + strlen(names), sizeof names - strlen(names), "%s<%s>", names[0] ? ", " : "",
               *l);
    const char *near = fmb_suggest_list(name, known);
    if (!known[0])
      return urdf_fail(c, k, where, "unknown element <%s> in <%s> (it takes none)", name,
                       (const char *)node->name);
    return urdf_fail(c, k, where, "unknown element <%s> in <%s>%s%s%s (known: %s)", name,
                     (const char *)node->name, near ? "; did you mean <" : "", near ? near : "",
                     near ? ">?" : "", names);
  }
  return FMB_OK;
}
