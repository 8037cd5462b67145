/* The URDF reader's shared parts (internal to urdf_read.c, urdf_inertial.c and
 * urdf_geometry.c): the reading context, located failures, numbers in attributes, <origin>,
 * the check of an element's children against the known and the ignored ones. */
#ifndef FLEXMB_IO_URDF_INTERNAL_H
#define FLEXMB_IO_URDF_INTERNAL_H

#include <stdint.h>

#include <libxml/tree.h>

#include "util/names.h"
#include "io/urdf_read.h"
#include "util/bounds.h"

#define URDF_IGNORED_MAX 16
#define URDF_WARN_MAX 20
#define URDF_MAX_BYTES ((uint64_t)64 << 20) /* a URDF file: more is refused with its size */
#ifndef URDF_MAX_BODIES /* bodies of a model with its URDF links (urdf_read.c) */
#define URDF_MAX_BODIES FMB_BOUND_BODIES
#endif

typedef struct urdf_ctx {
  const char *file; /* the URDF path, for messages */
  fmb_error *err;
  fmb_model_spec *spec;
  int src;                      /* spec->sources index + 1 of this file */
  const fmbi_urdf_entry *entry; /* prefix, parent, origin */
  xmlNodePtr robot;
  int geom_cap; /* spec->geoms has room for this many (urdf_geometry.c appends) */
  /* the robot-level <material>s by name (urdf_geometry.c, made at the first lookup) */
  int materials_made, n_materials;
  fmbi_names materials;
  xmlNodePtr *material_node;
  xmlChar **material_name;
  /* warnings of this file: the first URDF_WARN_MAX said, the rest counted (urdf_warn) */
  int n_warned, n_unsaid, unsaid_line;
  /* elements read past (no dynamics), for the one summarizing warning */
  int n_ignored;
  struct {
    const char *prefix; /* namespace prefix of an extension element (drake:...), or NULL;
                         * for an attribute, the element that carries it */
    int attr;           /* 1: an attribute URDF does not define (<dynamics mu_viscous>) */
    const char *name;
    int count, line;
  } ignored[URDF_IGNORED_MAX];
} urdf_ctx;

/* "link 'x'" / "joint 'x'" for messages */
typedef struct urdf_where {
  char s[FMB_NAME_MAX * 2];
} urdf_where;

/* A failure at node's line (FMB_ERR_INPUT); returns FMB_ERR_INPUT. */
fmb_status urdf_fail(urdf_ctx *c, xmlNodePtr node, const char *where, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* A warning of this file to spec->warnings; past URDF_WARN_MAX, counted for one summary. */
void urdf_warn(urdf_ctx *c, int line, const char *where, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
int urdf_line(xmlNodePtr node);
/* Is node the element `name` (no namespace)? */
int urdf_is(xmlNodePtr node, const char *name);
/* Attribute attr of node as exactly n finite numbers; absent: *present = 0 (NULL present:
 * a missing attribute is an error) and out untouched. */
fmb_status urdf_numbers(urdf_ctx *c, xmlNodePtr node, const char *attr, int n, double *out,
                        int *present, const char *where);
/* The single child element `name` of node (NULL if none; two are an error). */
fmb_status urdf_child(urdf_ctx *c, xmlNodePtr node, const char *name, const char *where,
                      xmlNodePtr *out);
/* <origin xyz rpy> under node (identity when absent): x_parent = R x + xyz. */
fmb_status urdf_origin(urdf_ctx *c, xmlNodePtr node, const char *where, double xyz[3], double R[9]);
/* Every child element of node is in known or in ignored (NULL-terminated lists; ignored ones
 * are counted for the summary; so are node's own attributes that URDF does not define for
 * it, e.g. Gazebo's <dynamics K D>), or is a tool's extension in a namespace of its own
 * (<drake:...>, counted as ignored too: an extension carries no URDF dynamics); any other is
 * an error naming the known ones. */
fmb_status urdf_check_children(urdf_ctx *c, xmlNodePtr node, const char *where,
                               const char *const *known, const char *const *ignored);

/* urdf_inertial.c: a link's <inertial> into mass, centroid and centroidal inertia in the link
 * frame (all zero without one: a massless link), with the lines of mass and inertia. */
fmb_status urdf_inertial(urdf_ctx *c, xmlNodePtr link, const char *where, fmb_body_spec *b);
/* urdf_geometry.c: a link's <visual> and <collision> shapes appended to the spec. */
fmb_status urdf_link_geoms(urdf_ctx *c, xmlNodePtr link, const char *where, const char *body);
/* Release the material table (a context that made none too). */
void urdf_materials_free(urdf_ctx *c);

#endif
