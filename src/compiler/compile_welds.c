/* Compiler stage 2, welds: a body on a fixed hinge is merged into its parent as one composite
 * rigid body (conventions §3: B'10 joins B10 as B^10). Each spec body gets its owner, the
 * body it is merged into (itself when not welded; -1 when its chain of fixed hinges reaches
 * B0: it is then part of the inertial frame, a URDF root link welded in place), and its frame
 * in the owner's frame (the inertial frame for owner -1). */
#include <string.h>

#include "compiler/compile_internal.h"
#include "util/vec3.h"

fmb_status fmbi_compile_welds(fmbi_compile *c) {
  const fmb_model_spec *spec = c->spec;
  for (int i = 0; i < c->nb; i++) {
    int b = i;
    double R[9], t[3];
    m3_identity(R);
    v3_set(t, 0, 0, 0);
    while (b >= 0 && spec->hinges[c->parent_h[b]].type == FMB_HINGE_FIXED) {
      const fmb_hinge_spec *h = &spec->hinges[c->parent_h[b]];
      /* child frame in parent frame: x_P = D0 x_C + (p + D0 a); compose. */
      double R2[9], t2[3], Da[3];
      m3_mul(R2, h->D0, R);
      m3_mulv(Da, h->D0, h->a);
      m3_mulv(t2, h->D0, t);
      v3_add(t2, t2, Da);
      v3_add(t2, t2, h->p);
      memcpy(R, R2, sizeof R);
      v3_copy(t, t2);
      b = c->hpar[c->parent_h[b]];
    }
    c->owner[i] = b;
    memcpy(c->oR + 9 * i, R, sizeof R);
    v3_copy(c->ot + 3 * i, t);
  }
  /* each owner's members in file order: built from the last body back */
  for (int i = 0; i < c->nb; i++)
    c->member[i] = -1;
  for (int k = c->nb - 1; k >= 0; k--) {
    int o = c->owner[k];
    c->next[k] = o >= 0 ? c->member[o] : -1;
    if (o >= 0)
      c->member[o] = k;
  }
  return FMB_OK;
}
