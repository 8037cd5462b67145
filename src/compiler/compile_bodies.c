/* Compiler stage 4, body terms: the mass description of every compiled body about its frame
 * origin (model_internal.h): m, S0, D0 and J0 = tr(D0) E - D0; a composite of welded rigid
 * bodies by the parallel-axis theorem, a flexible body by its modal invariants
 * (compile_modal.c). */
#include <stdio.h>
#include <stdlib.h>

#include "compiler/compile_internal.h"
#include "util/vec3.h"

/* Rigid body about its frame origin from mass, centroid and centroidal inertia. */
static void rigid_moments(double m, const double *c, const double *Ic, double *S0, double *D0) {
  double Io[9];
  double cc = v3_dot(c, c);
  for (int r = 0; r < 3; r++) {
    S0[r] = m * c[r];
    for (int k = 0; k < 3; k++)
      Io[3 * r + k] = Ic[3 * r + k] + m * ((r == k ? cc : 0.0) - c[r] * c[k]);
  }
  double ht = 0.5 * m3_trace(Io);
  for (int i = 0; i < 9; i++)
    D0[i] = (i % 4 == 0 ? ht : 0.0) - Io[i];
}

/* Compiled body b owned by spec body i: the sum of its members k, each with its centroid and
 * inertia in the owner frame. */
static void rigid_composite(const fmbi_compile *c, fmbi_body *b, int i) {
  b->nmodes = 0;
  b->dim = 6;
  b->mass = 0;
  for (int k = c->member[i]; k >= 0; k = c->next[k]) {
    const fmb_body_spec *mk = &c->spec->bodies[k];
    const double *R = c->oR + 9 * k;
    double ck[3], RI[9], Ic[9], S0k[3], D0k[9];
    m3_mulv(ck, R, mk->com);
    v3_add(ck, ck, c->ot + 3 * k);
    m3_mul(RI, R, mk->inertia);
    m3_mul_bt(Ic, RI, R);
    rigid_moments(mk->mass, ck, Ic, S0k, D0k);
    b->mass += mk->mass;
    v3_add(b->S0, b->S0, S0k);
    for (int q = 0; q < 9; q++)
      b->D0[q] += D0k[q];
  }
}

fmb_status fmbi_compile_bodies(fmbi_compile *c) {
  fmb_model *m = c->m;
  fmb_status st = fmbi_compile_alloc(c, FMB_MODEL_BODIES);
  if (st)
    return st;
  m->total_mass = 0;
  for (int j = 0; j < c->n; j++) {
    int i = c->order[j];
    fmbi_body *b = &m->body[j];
    const fmb_body_spec *bs = &c->spec->bodies[i];
    snprintf(b->name, sizeof b->name, "%s", bs->name);
    if (bs->modal) {
      if ((st = fmbi_compile_flexible(c, b, i)))
        return st;
    } else {
      rigid_composite(c, b, i);
    }
    m->total_mass += b->mass;
  }
  for (int j = 0; j < c->n; j++) {
    fmbi_body *b = &m->body[j];
    double tr = m3_trace(b->D0);
    for (int q = 0; q < 9; q++)
      b->J0[q] = (q % 4 == 0 ? tr : 0.0) - b->D0[q];
  }
  return FMB_OK;
}
