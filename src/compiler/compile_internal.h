/* The model compiler's stages (internal). fmb_model_compile (model_compile.c) runs them in
 * order on one context:
 *   validate  compile_validate.c  every judgement of the spec: names, hinges, topology,
 *                                 each rigid body's mass and inertia (compile_mass.c),
 *                                 flexible bodies' modal data (compile_modal.c),
 *                                 coordinate names, end effector;
 *   welds     compile_welds.c     the owner of each body and its frame in the owner's
 *                                 (conventions §3: B'10 joins B10 as B^10; owner -1: welded
 *                                 to B0), then the judgement of what welding made: each
 *                                 composite has mass (compile_mass.c), the end effector
 *                                 is on a moving body (compile_validate.c);
 *   order     compile_order.c     compiled bodies parents-first, file order otherwise;
 *   bodies    compile_bodies.c    body terms m, S0, D0, J0 (composites for welds), and the
 *                                 flexible bodies' modal invariants (compile_modal.c);
 *   layout    compile_layout.c    hinges re-parented to owners, the coordinates y (eq. 23),
 *                                 ancestor columns and G layout (eq. 79), workspace sizes;
 *   geoms     compile_geoms.c     body geometry moved into the compiled bodies' frames.
 * The stages after validate assume a valid spec: they fail only when out of memory. */
#ifndef FLEXMB_COMPILE_INTERNAL_H
#define FLEXMB_COMPILE_INTERNAL_H

#include <stddef.h>

#include "engine/model_internal.h"
#include "util/errors.h"
#include "util/names.h"

typedef struct fmbi_compile {
  const fmb_model_spec *spec;
  fmb_error *err;
  int nb, nh;      /* spec bodies and hinges */
  int *parent_h;   /* [nb] spec hinge whose child is spec body i */
  int *hpar;       /* [nh] parent spec body of hinge j, -1 for B0 */
  int *hchi;       /* [nh] child spec body of hinge j */
  int *attach;     /* [nh] attachment point of hinge j on a flexible parent, else -1 */
  int *tip_node;   /* [nb] FE node of a flexible body's tip point, else -1 */
  int *owner;      /* [nb] spec body that body i is welded into (itself if not welded, -1 if
                    * welded to B0) */
  double *oR, *ot; /* [nb][9], [nb][3] body i's frame in its owner's: x_o = R x + t */
  int *member;     /* [nb] the first spec body owned by body i (itself if not welded into
                    * another), -1 if none: the bodies a composite sums, in file order */
  int *next;       /* [nb] the next body of the same owner, -1 after the last */
  int n;           /* compiled bodies */
  int *order;      /* [n] spec body of compiled body c */
  int *cidx;       /* [nb] compiled body of spec body i (its owner's) */
  fmb_model *m;    /* the model being built */
  fmbi_names bodies, hinges; /* spec body and hinge names to their indices (validate) */
} fmbi_compile;

/* Fill the error record: status FMB_ERR_INPUT, the spec's file, line, where
 * and the message; returns FMB_ERR_INPUT. fmbi_compile_nomem: FMB_ERR_NOMEM. */
fmb_status fmbi_compile_fail(fmbi_compile *c, int line, const char *where, const char *fmt, ...)
    FMB_PRINTF(4, 5);
fmb_status fmbi_compile_nomem(fmbi_compile *c);
/* The same in the file a body or hinge was read from (its src: fmb_body_spec.src). */
fmb_status fmbi_compile_fail_src(fmbi_compile *c, int src, int line, const char *where,
                                 const char *fmt, ...) FMB_PRINTF(5, 6);
const char *fmbi_compile_src_file(const fmbi_compile *c, int src);
/* The n values v of a field within +-bound (unit), at line of entry `where` in file src. */
fmb_status fmbi_compile_check_bound(fmbi_compile *c, int src, int line, const char *where,
                                    const char *field, const double *v, int n, double bound,
                                    const char *unit);

/* Every array of a stage of the model (model_buffers.h), or of one of its bodies, zeroed, with
 * their counts as the model or the body holds them now; FMB_ERR_NOMEM when one fails (those
 * made are freed with the model). */
fmb_status fmbi_compile_alloc(fmbi_compile *c, fmbi_model_stage stage);
fmb_status fmbi_compile_alloc_body(fmbi_compile *c, fmbi_body *b, fmbi_body_stage stage);

fmb_status fmbi_compile_validate(fmbi_compile *c);
fmb_status fmbi_compile_welds(fmbi_compile *c);
fmb_status fmbi_compile_order(fmbi_compile *c);
fmb_status fmbi_compile_bodies(fmbi_compile *c);
fmb_status fmbi_compile_layout(fmbi_compile *c);
fmb_status fmbi_compile_geoms(fmbi_compile *c);
fmb_status fmbi_compile_actuators(fmbi_compile *c); /* compile_actuators.c, after the layout */

/* compile_validate.c, after welds: the end effector is on a moving body; some body moves. */
fmb_status fmbi_compile_validate_welded(fmbi_compile *c);
/* compile_mass.c: a rigid body's own mass and inertia (finite, within bounds, mass >= 0, the
 * inertia symmetric, positive definite with mass, semidefinite without, a mass
 * distribution's); after welds, every moving composite has mass. */
fmb_status fmbi_compile_check_rigid(fmbi_compile *c, int body);
fmb_status fmbi_compile_check_composites(fmbi_compile *c);

/* compile_modal.c: the judgement of a flexible body's modal data (with its tip node and the
 * attachment points of the hinges it carries), and its invariants (model_internal.h). */
fmb_status fmbi_compile_check_flexible(fmbi_compile *c, int body);
fmb_status fmbi_compile_flexible(fmbi_compile *c, fmbi_body *b, int body);

/* Small helpers shared by the stages. */
/* the spec body of a name (once validate has read the names), -1 if none */
int fmbi_compile_find_body(const fmbi_compile *c, const char *name);
int fmbi_compile_finite(const double *x, int n);
int fmbi_compile_hinge_nq(fmb_hinge_type type); /* 6 free, 1 revolute, 0 fixed */
/* Modal coordinate name: "a" + digits of the body name ("B11" -> "a11_2"), else name. */
void fmbi_compile_modal_coord_name(char *out, size_t sz, const char *body, int k);

#endif
