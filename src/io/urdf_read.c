/* URDF robot descriptions (docs/file_formats.md, "URDF"): the document, the links and joints,
 * their tree, and the spec they make. A link becomes a rigid body (urdf_inertial.c; its
 * shapes urdf_geometry.c), a joint a hinge from its parent link to its child link:
 *   p = <origin xyz> (parent link frame), D0 = R(<origin rpy>), a = 0,
 *   axis = <axis xyz> normalized (URDF's default 1 0 0), in the child frame (= the joint
 *   frame, which is the child link's frame in URDF),
 *   revolute, continuous -> revolute; prismatic -> prismatic; fixed -> fixed (merged by the
 *   compiler's welds); floating -> free.
 * The root link is welded (a fixed hinge named after it) to the entry's parent at its origin. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>

#include "io/urdf_internal.h"
#include "util/errors.h"
#include "util/suggest.h"
#include "util/vec3.h"

typedef struct urdf_link {
  xmlNodePtr node;
  char name[FMB_NAME_MAX]; /* prefixed */
  int parent_joint;        /* -1: none (the root) */
} urdf_link;

typedef struct urdf_joint {
  xmlNodePtr node;
  char name[FMB_NAME_MAX]; /* prefixed */
  int parent, child;       /* links */
} urdf_joint;

typedef struct urdf_tree {
  int nl, nj;
  urdf_link *link;
  urdf_joint *joint;
} urdf_tree;

/* ---- the document ---------------------------------------------------------------------- */

static int is_xacro_ns(xmlNsPtr ns) {
  return ns && ((ns->href && strstr((const char *)ns->href, "xacro")) ||
                (ns->prefix && !strcmp((const char *)ns->prefix, "xacro")));
}

/* A xacro file (an element or attribute in the xacro namespace, or "${...}" / "$(...)" in a
 * value) is refused: xacro, ROS's macro processor, makes the URDF from it. The namespace's
 * declaration alone is not: xacro's output keeps it on <robot>. */
static fmb_status check_xacro(urdf_ctx *c, xmlNodePtr n) {
  static const char *hint = "this is a xacro file, not URDF: run xacro first "
                            "(xacro robot.urdf.xacro > robot.urdf)";
  for (; n; n = n->next) {
    if (n->type != XML_ELEMENT_NODE)
      continue;
    if (is_xacro_ns(n->ns))
      return urdf_fail(c, n, "", "element <%s:%s>: %s",
                       n->ns->prefix ? (const char *)n->ns->prefix : "xacro", (const char *)n->name,
                       hint);
    for (xmlAttrPtr a = n->properties; a; a = a->next) {
      xmlChar *v = xmlNodeGetContent((xmlNodePtr)a);
      int expr = v && (strstr((const char *)v, "${") || strstr((const char *)v, "$("));
      xmlFree(v);
      if (is_xacro_ns(a->ns) || expr)
        return urdf_fail(
            c, n, "", "attribute %s of <%s> %s: %s", (const char *)a->name, (const char *)n->name,
            expr ? "holds a xacro expression (${...} or $(...))" : "is in the xacro namespace",
            hint);
    }
    fmb_status st = check_xacro(c, n->children);
    if (st)
      return st;
  }
  return FMB_OK;
}

/* The line of the first "<!ENTITY" of the file (1 if none is found). */
static int entity_line(const char *file) {
  static const char key[] = "<!ENTITY";
  FILE *fp = fopen(file, "rb");
  int line = 1, k = 0, ch;
  while (fp && key[k] && (ch = getc(fp)) != EOF) {
    line += ch == '\n';
    k = ch == key[k] ? k + 1 : ch == key[0];
  }
  if (fp)
    fclose(fp);
  return key[k] ? 1 : line;
}

/* A document type that declares entities is refused: URDF has none, and flexmb expands none
 * (an external one would read another file, an internal one could grow without bound). An
 * external DTD named by <!DOCTYPE robot SYSTEM "..."> is never loaded. */
static fmb_status check_entities(urdf_ctx *c, xmlDocPtr doc) {
  xmlDtdPtr dtd = doc->intSubset;
  if (!dtd || (!dtd->entities && !dtd->pentities))
    return FMB_OK;
  return fmb_errorf(c->err, FMB_ERR_INPUT, c->file, entity_line(c->file), "",
                    "the document type declares entities (<!ENTITY ...>): URDF has none, and "
                    "flexmb neither expands nor loads them; write their text in the file");
}

/* Parse the file: no network, no entity substitution, no DTD loaded, libxml2 silent (its
 * message is ours); a document declaring entities is refused (check_entities). */
static fmb_status open_doc(urdf_ctx *c, xmlDocPtr *doc) {
  FILE *fp = fopen(c->file, "rb");
  if (!fp)
    return fmb_errorf(c->err, FMB_ERR_IO, c->entry ? c->spec->file : c->file,
                      c->entry ? c->entry->line : 0, "urdf", "cannot open URDF file '%s': %s",
                      c->file, strerror(errno));
  fclose(fp);
  xmlInitParser();
  xmlParserCtxtPtr px = xmlNewParserCtxt();
  if (!px)
    return fmb_errorf(c->err, FMB_ERR_NOMEM, c->file, 0, "", "out of memory");
  *doc = xmlCtxtReadFile(px, c->file, NULL,
                         XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING |
                             XML_PARSE_BIG_LINES);
  fmb_status st = FMB_OK;
  if (!*doc) {
    xmlErrorPtr e = xmlCtxtGetLastError(px);
    char msg[512] = "not well-formed XML";
    if (e && e->message) {
      snprintf(msg, sizeof msg, "%s", e->message);
      msg[strcspn(msg, "\n")] = '\0';
    }
    st = fmb_errorf(c->err, FMB_ERR_INPUT, c->file, e ? e->line : 0, "", "malformed XML: %s", msg);
  } else
    st = check_entities(c, *doc);
  xmlFreeParserCtxt(px);
  return st;
}

/* ---- names ----------------------------------------------------------------------------- */

/* The prefixed name of a link or joint: letters, digits, '_', '-', '.' (the model file's). */
static fmb_status read_name(urdf_ctx *c, xmlNodePtr n, const char *kind, char *out) {
  xmlChar *v = xmlGetNoNsProp(n, (const xmlChar *)"name");
  if (!v)
    return urdf_fail(c, n, "", "a <%s> without a name", kind);
  int ok = v[0] != 0, len = (int)strlen(c->entry->prefix) + (int)strlen((const char *)v);
  for (const xmlChar *s = v; *s; s++)
    ok &= isalnum(*s) || *s == '_' || *s == '-' || *s == '.';
  if (ok && len < FMB_NAME_MAX)
    snprintf(out, FMB_NAME_MAX, "%s%s", c->entry->prefix, (const char *)v);
  fmb_status st = FMB_OK;
  if (!ok)
    st = urdf_fail(c, n, "",
                   "%s name '%.60s' is not a valid name (letters, digits, '_', '-', "
                   "'.')",
                   kind, (const char *)v);
  else if (len >= FMB_NAME_MAX)
    st = urdf_fail(c, n, "",
                   "%s name '%s%.60s' is too long (at most %d characters with the "
                   "prefix)",
                   kind, c->entry->prefix, (const char *)v, FMB_NAME_MAX - 1);
  xmlFree(v);
  return st;
}

/* The coordinate of a joint: its prefixed name made an identifier: every character other than
 * a letter, a digit or '_' becomes '_', a leading digit gets a '_' before it, and a name
 * ending in "_deg" (reserved for degree-valued inputs) a '_' after it. */
static void coord_name(const char *name, char *out) {
  size_t k = 0;
  if (isdigit((unsigned char)name[0]))
    out[k++] = '_';
  for (const char *s = name; *s && k + 2 < FMB_NAME_MAX; s++)
    out[k++] = isalnum((unsigned char)*s) || *s == '_' ? *s : '_';
  out[k] = '\0';
  if (k >= 4 && !strcmp(out + k - 4, "_deg"))
    out[k++] = '_', out[k] = '\0';
}

/* ---- the tree -------------------------------------------------------------------------- */

static const char *link_next(int i, void *t) {
  const urdf_tree *tr = t;
  return i < tr->nl ? tr->link[i].name : NULL;
}

static int find_link(const urdf_tree *t, const char *name) {
  for (int i = 0; i < t->nl; i++)
    if (!strcmp(t->link[i].name, name))
      return i;
  return -1;
}

/* <parent link> / <child link> of joint j: an existing link, by its prefixed name. */
static fmb_status joint_end(urdf_ctx *c, urdf_tree *t, int j, const char *which, int *out) {
  urdf_joint *jt = &t->joint[j];
  char where[FMB_NAME_MAX + 16];
  snprintf(where, sizeof where, "joint '%s'", jt->name);
  xmlNodePtr e;
  fmb_status st = urdf_child(c, jt->node, which, where, &e);
  if (st)
    return st;
  xmlChar *v = e ? xmlGetNoNsProp(e, (const xmlChar *)"link") : NULL;
  if (!v)
    return urdf_fail(c, e ? e : jt->node, where, "needs <%s link=\"...\">", which);
  char name[FMB_NAME_MAX * 2];
  snprintf(name, sizeof name, "%s%s", c->entry->prefix, (const char *)v);
  xmlFree(v);
  *out = find_link(t, name);
  if (*out >= 0)
    return FMB_OK;
  const char *near = fmb_suggest(name, link_next, t);
  return urdf_fail(c, e, where, "%s link '%s' does not exist%s%s%s", which, name,
                   near ? " (did you mean '" : "", near ? near : "", near ? "'?)" : "");
}

static fmb_status collect(urdf_ctx *c, urdf_tree *t) {
  for (xmlNodePtr n = c->robot->children; n; n = n->next) {
    int is_link = urdf_is(n, "link");
    if (!is_link && !urdf_is(n, "joint"))
      continue;
    void *arr = is_link ? (void *)t->link : (void *)t->joint;
    int cnt = is_link ? t->nl : t->nj;
    size_t sz = is_link ? sizeof(urdf_link) : sizeof(urdf_joint);
    arr = realloc(arr, sz * (size_t)(cnt + 1));
    if (!arr)
      return fmb_errorf(c->err, FMB_ERR_NOMEM, c->file, urdf_line(n), "", "out of memory");
    char *name;
    if (is_link) {
      t->link = arr;
      t->link[cnt] = (urdf_link){.node = n, .parent_joint = -1};
      name = t->link[t->nl++].name;
    } else {
      t->joint = arr;
      t->joint[cnt] = (urdf_joint){.node = n, .parent = -1, .child = -1};
      name = t->joint[t->nj++].name;
    }
    const char *kind = is_link ? "link" : "joint";
    fmb_status st = read_name(c, n, kind, name);
    char where[FMB_NAME_MAX + 16];
    snprintf(where, sizeof where, "%s '%s'", kind, name);
    for (int k = 0; !st && k < cnt; k++) {
      xmlNodePtr other = is_link ? t->link[k].node : t->joint[k].node;
      if (!strcmp(is_link ? t->link[k].name : t->joint[k].name, name))
        st = urdf_fail(c, n, where, "a second %s of this name (first at line %d)", kind,
                       urdf_line(other));
    }
    if (st)
      return st;
  }
  if (!t->nl)
    return urdf_fail(c, c->robot, "", "the robot has no <link>");
  return FMB_OK;
}

/* Each joint's ends; one parent per link; one root; no cycle. */
static fmb_status build_tree(urdf_ctx *c, urdf_tree *t, int *root) {
  fmb_status st;
  for (int j = 0; j < t->nj; j++) {
    urdf_joint *jt = &t->joint[j];
    char where[FMB_NAME_MAX + 16];
    snprintf(where, sizeof where, "joint '%s'", jt->name);
    if ((st = joint_end(c, t, j, "parent", &jt->parent)) ||
        (st = joint_end(c, t, j, "child", &jt->child)))
      return st;
    if (jt->parent == jt->child)
      return urdf_fail(c, jt->node, where, "joins link '%s' to itself", t->link[jt->child].name);
    int other = t->link[jt->child].parent_joint;
    if (other >= 0)
      return urdf_fail(c, jt->node, where,
                       "link '%s' has two parents: joint '%s' (line %d) already has it as child",
                       t->link[jt->child].name, t->joint[other].name,
                       urdf_line(t->joint[other].node));
    t->link[jt->child].parent_joint = j;
  }
  *root = -1;
  for (int i = 0; i < t->nl; i++)
    if (t->link[i].parent_joint < 0) {
      if (*root >= 0) {
        char where[FMB_NAME_MAX + 16];
        snprintf(where, sizeof where, "link '%s'", t->link[i].name);
        return urdf_fail(c, t->link[i].node, where,
                         "more than one root link: '%s' (line %d) and '%s' have no parent "
                         "joint (a URDF tree has one root)",
                         t->link[*root].name, urdf_line(t->link[*root].node), t->link[i].name);
      }
      *root = i;
    }
  for (int i = 0; i < t->nl; i++) { /* one root and one parent each: unreached = a cycle */
    int b = i, steps = 0;
    while (t->link[b].parent_joint >= 0 && steps++ <= t->nl)
      b = t->joint[t->link[b].parent_joint].parent;
    if (b != *root || *root < 0) {
      const urdf_joint *jt = &t->joint[t->link[i].parent_joint];
      char where[FMB_NAME_MAX + 16];
      snprintf(where, sizeof where, "joint '%s'", jt->name);
      return urdf_fail(c, jt->node, where,
                       "the joints form a cycle through link '%s' (it is not reached from a "
                       "root link)",
                       t->link[i].name);
    }
  }
  return FMB_OK;
}

/* ---- links and joints ------------------------------------------------------------------ */

static fmb_status read_link(urdf_ctx *c, const urdf_link *l, fmb_body_spec *b) {
  static const char *const known[] = {"inertial", "visual", "collision", NULL};
  static const char *const ignored[] = {"self_collision_checking", NULL};
  char where[FMB_NAME_MAX + 16];
  snprintf(where, sizeof where, "link '%s'", l->name);
  memset(b, 0, sizeof *b);
  snprintf(b->name, sizeof b->name, "%s", l->name);
  b->line = urdf_line(l->node);
  b->src = c->src;
  fmb_status st = urdf_check_children(c, l->node, where, known, ignored);
  if (!st)
    st = urdf_inertial(c, l->node, where, b);
  if (!st)
    st = urdf_link_geoms(c, l->node, where, b->name);
  return st;
}

/* <axis xyz>: URDF's default 1 0 0; a unit vector (normalized); zero is an error. */
static fmb_status read_axis(urdf_ctx *c, xmlNodePtr jn, const char *where, fmb_hinge_spec *h) {
  static const char *const none[] = {NULL};
  xmlNodePtr ax;
  v3_set(h->axis, 1, 0, 0);
  fmb_status st = urdf_child(c, jn, "axis", where, &ax);
  if (st || !ax)
    return st;
  h->axis_line = urdf_line(ax);
  if ((st = urdf_check_children(c, ax, where, none, none)) ||
      (st = urdf_numbers(c, ax, "xyz", 3, h->axis, &(int){0}, where)))
    return st;
  double n = sqrt(v3_dot(h->axis, h->axis));
  if (!(n > 0) || !isfinite(n))
    return urdf_fail(c, ax, where, "<axis xyz> must not be zero (got %g %g %g)", h->axis[0],
                     h->axis[1], h->axis[2]);
  v3_scale(h->axis, h->axis, 1.0 / n);
  return FMB_OK;
}

/* <dynamics damping friction>: damping >= 0 kept, friction reported as ignored. */
static fmb_status read_dynamics(urdf_ctx *c, xmlNodePtr jn, const char *where, fmb_hinge_spec *h) {
  static const char *const none[] = {NULL};
  xmlNodePtr d;
  double friction = 0;
  fmb_status st = urdf_child(c, jn, "dynamics", where, &d);
  if (st || !d)
    return st;
  h->damping_line = urdf_line(d);
  if ((st = urdf_check_children(c, d, where, none, none)) ||
      (st = urdf_numbers(c, d, "damping", 1, &h->damping, &(int){0}, where)) ||
      (st = urdf_numbers(c, d, "friction", 1, &friction, &(int){0}, where)))
    return st;
  if (h->damping < 0)
    return urdf_fail(c, d, where, "damping must be >= 0, got %g", h->damping);
  if (friction != 0)
    fmb_spec_warn(c->spec, c->file, urdf_line(d), where,
                  "friction %g ignored (no joint friction in flexmb; the damping is kept)",
                  friction);
  return FMB_OK;
}

/* <limit lower upper effort velocity>: revolute and prismatic joints keep the position limits
 * (when lower or upper is given; the other then defaults to 0, URDF's rule) and the effort, a
 * continuous one the effort alone; the velocity is read and not kept. */
static fmb_status read_limit(urdf_ctx *c, xmlNodePtr jn, const char *where, int continuous,
                             fmb_hinge_spec *h) {
  static const char *const none[] = {NULL};
  xmlNodePtr l;
  int has_lo = 0, has_up = 0;
  double v = 0;
  fmb_status st = urdf_child(c, jn, "limit", where, &l);
  if (st || !l)
    return st;
  h->limits_line = urdf_line(l);
  if ((st = urdf_check_children(c, l, where, none, none)) ||
      (st = urdf_numbers(c, l, "lower", 1, &h->lower, &has_lo, where)) ||
      (st = urdf_numbers(c, l, "upper", 1, &h->upper, &has_up, where)) ||
      (st = urdf_numbers(c, l, "effort", 1, &h->effort, &(int){0}, where)) ||
      (st = urdf_numbers(c, l, "velocity", 1, &v, &(int){0}, where)))
    return st;
  if (h->effort < 0)
    return urdf_fail(c, l, where, "effort must be >= 0, got %g", h->effort);
  h->has_limits = !continuous && (has_lo || has_up);
  if (!h->has_limits)
    h->lower = h->upper = 0;
  if (h->has_limits && !(h->lower <= h->upper))
    return urdf_fail(c, l, where, "lower (%g) must not be above upper (%g)", h->lower, h->upper);
  return FMB_OK;
}

/* type: revolute | continuous | prismatic | fixed | floating (planar: not supported). */
static fmb_status joint_type(urdf_ctx *c, xmlNodePtr jn, const char *where, fmb_hinge_type *type,
                             int *continuous) {
  static const char *const types[] = {"revolute", "continuous", "prismatic",
                                      "fixed",    "floating",   NULL};
  static const fmb_hinge_type map[] = {FMB_HINGE_REVOLUTE, FMB_HINGE_REVOLUTE, FMB_HINGE_PRISMATIC,
                                       FMB_HINGE_FIXED, FMB_HINGE_FREE};
  xmlChar *v = xmlGetNoNsProp(jn, (const xmlChar *)"type");
  if (!v)
    return urdf_fail(c, jn, where,
                     "needs a type (revolute, continuous, prismatic, fixed, "
                     "floating)");
  int k = 0;
  while (types[k] && strcmp(types[k], (const char *)v))
    k++;
  fmb_status st = FMB_OK;
  if (!strcmp((const char *)v, "planar"))
    st = urdf_fail(c, jn, where,
                   "type planar is not supported (no planar hinge in flexmb: "
                   "model it as two prismatic joints and a revolute one)");
  else if (!types[k]) {
    const char *near = fmb_suggest_list((const char *)v, types);
    st = urdf_fail(c, jn, where,
                   "unknown joint type '%.40s'%s%s%s (revolute, continuous, "
                   "prismatic, fixed, floating)",
                   (const char *)v, near ? "; did you mean '" : "", near ? near : "",
                   near ? "'?" : "");
  } else {
    *type = map[k];
    *continuous = k == 1;
  }
  xmlFree(v);
  return st;
}

static fmb_status read_joint(urdf_ctx *c, const urdf_tree *t, const urdf_joint *jt,
                             fmb_hinge_spec *h) {
  static const char *const known[] = {"origin",   "parent", "child", "axis",
                                      "dynamics", "limit",  NULL};
  static const char *const ignored[] = {"safety_controller", "calibration", NULL};
  char where[FMB_NAME_MAX + 16];
  snprintf(where, sizeof where, "joint '%s'", jt->name);
  memset(h, 0, sizeof *h);
  snprintf(h->name, sizeof h->name, "%s", jt->name);
  snprintf(h->parent, sizeof h->parent, "%s", t->link[jt->parent].name);
  snprintf(h->child, sizeof h->child, "%s", t->link[jt->child].name);
  h->line = urdf_line(jt->node);
  h->src = c->src;
  int continuous = 0;
  xmlNodePtr mimic;
  fmb_status st = urdf_child(c, jt->node, "mimic", where, &mimic);
  if (!st && mimic)
    return urdf_fail(c, mimic, where,
                     "<mimic> is not supported (a joint driven by another: "
                     "flexmb has no joint couplings)");
  if (!st)
    st = urdf_check_children(c, jt->node, where, known, ignored);
  if (!st)
    st = joint_type(c, jt->node, where, &h->type, &continuous);
  if (!st)
    st = urdf_origin(c, jt->node, where, h->p, h->D0);
  if (st)
    return st;
  h->D0_line = h->line;
  if (h->type == FMB_HINGE_FREE) {
    static const char *const sfx[6] = {"_x", "_y", "_z", "_alpha", "_beta", "_gamma"};
    char base[FMB_NAME_MAX];
    coord_name(jt->name, base);
    for (int k = 0; k < 6; k++)
      snprintf(h->coord[k], FMB_NAME_MAX, "%.*s%s", FMB_NAME_MAX - 8, base, sfx[k]);
    return FMB_OK;
  }
  if (h->type == FMB_HINGE_FIXED)
    return FMB_OK;
  coord_name(jt->name, h->coord[0]);
  if ((st = read_axis(c, jt->node, where, h)) || (st = read_dynamics(c, jt->node, where, h)))
    return st;
  return read_limit(c, jt->node, where, continuous, h);
}

/* ---- the spec -------------------------------------------------------------------------- */

/* The file as one more source of the spec: c->src. */
static fmb_status add_source(urdf_ctx *c) {
  fmb_model_spec *s = c->spec;
  char(*l)[FMB_PATH_MAX] = realloc(s->sources, sizeof *l * (size_t)(s->n_sources + 1));
  if (!l)
    return fmb_errorf(c->err, FMB_ERR_NOMEM, c->file, 0, "", "out of memory");
  s->sources = l;
  snprintf(l[s->n_sources], FMB_PATH_MAX, "%s", c->file);
  c->src = ++s->n_sources;
  return FMB_OK;
}

/* The root link's weld to the entry's parent, at the entry's line of the model file. */
static void root_weld(urdf_ctx *c, const urdf_link *root, fmb_hinge_spec *h) {
  const fmb_urdf_entry *e = c->entry;
  memset(h, 0, sizeof *h);
  snprintf(h->name, sizeof h->name, "%s", root->name);
  h->type = FMB_HINGE_FIXED;
  snprintf(h->parent, sizeof h->parent, "%s", e->parent);
  snprintf(h->child, sizeof h->child, "%s", root->name);
  memcpy(h->D0, e->R, sizeof h->D0);
  v3_copy(h->p, e->p);
  h->line = h->D0_line = e->line;
  h->src = 0;
}

/* The links as bodies and the joints (and the root's weld) as hinges of the spec. */
static fmb_status append_tree(urdf_ctx *c, const urdf_tree *t, int root) {
  fmb_model_spec *s = c->spec;
  fmb_body_spec *b = realloc(s->bodies, sizeof *b * (size_t)(s->n_bodies + t->nl));
  if (b)
    s->bodies = b;
  fmb_hinge_spec *h = b ? realloc(s->hinges, sizeof *h * (size_t)(s->n_hinges + t->nj + 1)) : NULL;
  if (!h)
    return fmb_errorf(c->err, FMB_ERR_NOMEM, c->file, 0, "", "out of memory");
  s->hinges = h;
  for (int i = 0; i < t->nl; i++) {
    fmb_status st = read_link(c, &t->link[i], &s->bodies[s->n_bodies]);
    if (st)
      return st;
    s->n_bodies++;
  }
  root_weld(c, &t->link[root], &s->hinges[s->n_hinges++]);
  for (int j = 0; j < t->nj; j++) {
    fmb_status st = read_joint(c, t, &t->joint[j], &s->hinges[s->n_hinges]);
    if (st)
      return st;
    s->n_hinges++;
  }
  return FMB_OK;
}

/* The elements (attr 0) or attributes (attr 1) read past, as "2 <gazebo>, 1 <dynamics K=>";
 * returns their count and lowers *first to the earliest line. */
static int ignored_list(const urdf_ctx *c, int attr, char *list, size_t n, int *first) {
  int total = 0;
  list[0] = '\0';
  for (int i = 0; i < c->n_ignored; i++) {
    if (c->ignored[i].attr != attr)
      continue;
    const char *pre = c->ignored[i].prefix, *name = c->ignored[i].name;
    size_t at = strlen(list);
    if (attr)
      snprintf(list + at, n - at, "%s%d <%s %s=>", total ? ", " : "", c->ignored[i].count, pre,
               name);
    else
      snprintf(list + at, n - at, "%s%d <%s%s%s>", total ? ", " : "", c->ignored[i].count,
               pre ? pre : "", pre ? ":" : "", name);
    total += c->ignored[i].count;
    if (!*first || (c->ignored[i].line && c->ignored[i].line < *first))
      *first = c->ignored[i].line;
  }
  return total;
}

/* One warning for everything read past (no dynamics in flexmb), at the first one's line. */
static void warn_ignored(urdf_ctx *c) {
  if (!c->n_ignored)
    return;
  char el[400], at[400], msg[900] = "";
  int first = 0, ne = ignored_list(c, 0, el, sizeof el, &first),
      na = ignored_list(c, 1, at, sizeof at, &first);
  if (ne)
    snprintf(msg, sizeof msg, "%d element%s without dynamics ignored: %s", ne, ne > 1 ? "s" : "",
             el);
  if (na)
    snprintf(msg + strlen(msg), sizeof msg - strlen(msg),
             "%s%d attribute%s URDF does not define ignored: %s", ne ? "; " : "", na,
             na > 1 ? "s" : "", at);
  xmlChar *name = xmlGetNoNsProp(c->robot, (const xmlChar *)"name");
  char where[FMB_NAME_MAX + 16];
  snprintf(where, sizeof where, "robot '%.*s'", FMB_NAME_MAX, name ? (const char *)name : "");
  xmlFree(name);
  fmb_spec_warn(c->spec, c->file, first, where, "%s", msg);
}

static fmb_status read_robot(urdf_ctx *c, xmlDocPtr doc) {
  static const char *const known[] = {"link", "joint", "material", NULL};
  static const char *const ignored[] = {"gazebo", "transmission", "mujoco", "frame", NULL};
  xmlNodePtr r = xmlDocGetRootElement(doc);
  fmb_status st = check_xacro(c, r);
  if (st)
    return st;
  if (!urdf_is(r, "robot"))
    return urdf_fail(c, r, "", "the root element is <%s>, not <robot>: not a URDF file",
                     r ? (const char *)r->name : "(none)");
  c->robot = r;
  if ((st = urdf_check_children(c, r, "robot", known, ignored)))
    return st;
  urdf_tree t = {0};
  int root = -1;
  if (!(st = add_source(c)) && !(st = collect(c, &t)) && !(st = build_tree(c, &t, &root)))
    st = append_tree(c, &t, root);
  free(t.link);
  free(t.joint);
  if (!st)
    warn_ignored(c);
  return st;
}

fmb_status fmb_urdf_append(fmb_model_spec *spec, const fmb_urdf_entry *e, fmb_error *err) {
  urdf_ctx c = {.file = e->path, .err = err, .spec = spec, .entry = e};
  xmlDocPtr doc = NULL;
  fmb_status st = open_doc(&c, &doc);
  if (!st)
    st = read_robot(&c, doc);
  xmlFreeDoc(doc);
  return st;
}
