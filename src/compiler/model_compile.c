/* Model compiler: fmb_model_spec -> immutable fmb_model, in the stages of compile_internal.h:
 * validate the description, merge welded bodies into composite rigid bodies (conventions §3:
 * B'10 joins B10 as B^10; bodies welded to B0 join the inertial frame), order the tree
 * parents-first, compute the body terms and the modal
 * inertia invariants of every flexible body, and lay out the generalized coordinates (eq. 23)
 * and the workspace, so that the per-step cost does not grow with the FE node count. */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compiler/compile_internal.h"
#include "util/errors.h"

fmb_status fmbi_compile_fail(fmbi_compile *c, int line, const char *where, const char *fmt, ...) {
  char msg[sizeof c->err->msg];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return fmb_errorf(c->err, FMB_ERR_INPUT, c->spec->file, line, where, "%s", msg);
}

const char *fmbi_compile_src_file(const fmbi_compile *c, int src) {
  const fmb_model_spec *s = c->spec;
  return src >= 1 && src <= s->n_sources && s->sources ? s->sources[src - 1] : s->file;
}

fmb_status fmbi_compile_fail_src(fmbi_compile *c, int src, int line, const char *where,
                                 const char *fmt, ...) {
  char msg[sizeof c->err->msg];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return fmb_errorf(c->err, FMB_ERR_INPUT, fmbi_compile_src_file(c, src), line, where, "%s", msg);
}

fmb_status fmbi_compile_check_bound(fmbi_compile *c, int src, int line, const char *where,
                                    const char *field, const double *v, int n, double bound,
                                    const char *unit) {
  for (int k = 0; k < n; k++)
    if (!(fabs(v[k]) <= bound)) {
      char f[32];
      snprintf(f, sizeof f, n > 1 ? "%s[%d]" : "%s", field, k);
      return fmbi_compile_fail_src(c, src, line, where,
                                   "%s = %.6g is beyond its bound: |%s| <= %g %s (larger values "
                                   "overflow in the products they enter)",
                                   f, v[k], f, bound, unit);
    }
  return FMB_OK;
}

fmb_status fmbi_compile_nomem(fmbi_compile *c) {
  return fmb_errorf(c->err, FMB_ERR_NOMEM, c->spec->file, 0, "", "out of memory");
}

int fmbi_compile_find_body(const fmbi_compile *c, const char *name) {
  return fmbi_names_find(&c->bodies, name);
}

int fmbi_compile_finite(const double *x, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return 0;
  return 1;
}

int fmbi_compile_hinge_nq(fmb_hinge_type type) {
  return type == FMB_HINGE_FREE                                      ? 6
         : type == FMB_HINGE_REVOLUTE || type == FMB_HINGE_PRISMATIC ? 1
                                                                     : 0;
}

void fmbi_compile_modal_coord_name(char *out, size_t sz, const char *body, int k) {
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

/* count elements (at least one) of size bytes, zeroed; NULL when out of memory or when the
 * size does not fit in a size_t */
static void *zeroed(long long count, size_t size) {
  size_t n = count > 1 ? (size_t)count : 1;
  return n > SIZE_MAX / size ? NULL : calloc(n, size);
}

fmb_status fmbi_compile_alloc(fmbi_compile *c, fmbi_model_stage stage) {
  fmb_model *m = c->m;
  int ok = 1;
#define FMB_MODEL_ALLOC(s, type, name, count)                                                      \
  if (s == stage)                                                                                  \
    ok &= (m->name = zeroed((long long)(count), sizeof(type))) != NULL;
  FMB_MODEL_BUFFERS(FMB_MODEL_ALLOC)
#undef FMB_MODEL_ALLOC
  return ok ? FMB_OK : fmbi_compile_nomem(c);
}

fmb_status fmbi_compile_alloc_body(fmbi_compile *c, fmbi_body *b, fmbi_body_stage stage) {
  int ok = 1;
#define FMB_BODY_ALLOC(s, type, name, count)                                                       \
  if (s == stage)                                                                                  \
    ok &= (b->name = zeroed((long long)(count), sizeof(type))) != NULL;
  FMB_BODY_BUFFERS(FMB_BODY_ALLOC)
#undef FMB_BODY_ALLOC
  return ok ? FMB_OK : fmbi_compile_nomem(c);
}

/* Every array of model_buffers.h, of each body and of the model. */
void fmb_model_free(fmb_model *m) {
  if (!m)
    return;
  for (int j = 0; m->body && j < m->n; j++) {
    fmbi_body *b = &m->body[j];
#define FMB_BODY_FREE(stage, type, name, count) free(b->name);
    FMB_BODY_BUFFERS(FMB_BODY_FREE)
#undef FMB_BODY_FREE
  }
#define FMB_MODEL_FREE(stage, type, name, count) free(m->name);
  FMB_MODEL_BUFFERS(FMB_MODEL_FREE)
#undef FMB_MODEL_FREE
  free(m);
}

static void context_free(fmbi_compile *c) {
  free(c->parent_h);
  free(c->hpar);
  free(c->hchi);
  free(c->attach);
  free(c->tip_node);
  free(c->owner);
  free(c->oR);
  free(c->ot);
  free(c->member);
  free(c->next);
  free(c->order);
  free(c->cidx);
  fmbi_names_free(&c->bodies);
  fmbi_names_free(&c->hinges);
  fmb_model_free(c->m);
}

static fmb_status context_alloc(fmbi_compile *c) {
  size_t nb = (size_t)(c->nb > 0 ? c->nb : 1), nh = (size_t)(c->nh > 0 ? c->nh : 1);
  c->parent_h = malloc(sizeof(int) * nb);
  c->hpar = malloc(sizeof(int) * nh);
  c->hchi = malloc(sizeof(int) * nh);
  c->attach = malloc(sizeof(int) * nh);
  c->tip_node = malloc(sizeof(int) * nb);
  c->owner = malloc(sizeof(int) * nb);
  c->oR = malloc(sizeof(double) * 9 * nb);
  c->ot = malloc(sizeof(double) * 3 * nb);
  c->member = malloc(sizeof(int) * nb);
  c->next = malloc(sizeof(int) * nb);
  c->order = malloc(sizeof(int) * nb);
  c->cidx = malloc(sizeof(int) * nb);
  c->m = calloc(1, sizeof *c->m);
  if (fmbi_names_init(&c->bodies, c->nb) || fmbi_names_init(&c->hinges, c->nh) || !c->parent_h ||
      !c->hpar || !c->hchi || !c->attach || !c->tip_node || !c->owner || !c->oR || !c->ot ||
      !c->member || !c->next || !c->order || !c->cidx || !c->m)
    return fmbi_compile_nomem(c);
  for (size_t i = 0; i < nb; i++)
    c->parent_h[i] = c->tip_node[i] = -1;
  for (size_t j = 0; j < nh; j++)
    c->attach[j] = -1;
  return FMB_OK;
}

fmb_model *fmb_model_compile(const fmb_model_spec *spec, fmb_error *err) {
  fmb_error local;
  fmbi_compile c = {.spec = spec, .err = err ? err : &local};
  fmb_error_clear(c.err);
  c.nb = spec->n_bodies;
  c.nh = spec->n_hinges;
  fmb_status st = context_alloc(&c);
  if (!st)
    st = fmbi_compile_validate(&c);
  if (!st)
    st = fmbi_compile_welds(&c);
  if (!st)
    st = fmbi_compile_check_composites(&c);
  if (!st)
    st = fmbi_compile_validate_welded(&c);
  if (!st)
    st = fmbi_compile_order(&c);
  if (!st) {
    c.m->n = c.n;
    snprintf(c.m->name, sizeof c.m->name, "%s", spec->name);
    st = fmbi_compile_bodies(&c);
  }
  if (!st)
    st = fmbi_compile_layout(&c);
  if (!st)
    st = fmbi_compile_geoms(&c);
  if (!st)
    st = fmbi_compile_actuators(&c);
  fmb_model *m = NULL;
  if (!st) {
    m = c.m;
    c.m = NULL;
  }
  context_free(&c);
  return m;
}
