/* Compiler stage 3, order: the compiled bodies are the spec bodies that are not welded into
 * another, parents first (a parent's index is below its children's, as the recursions of
 * eq. 24-73 and 79-102 need), in file order otherwise. Bodies welded to B0 are none of them. */
#include <stdlib.h>

#include "compiler/compile_internal.h"

fmb_status fmbi_compile_order(fmbi_compile *c) {
  char *placed = calloc((size_t)c->nb, 1);
  if (!placed)
    return fmbi_compile_nomem(c);
  int n = 0, progress = 1;
  while (progress) {
    progress = 0;
    for (int i = 0; i < c->nb; i++) {
      if (placed[i] || c->owner[i] != i)
        continue;
      int ph = c->parent_h[i];
      int pb = c->hpar[ph] < 0 ? -1 : c->owner[c->hpar[ph]];
      if (pb < 0 || placed[pb]) {
        placed[i] = 1;
        c->cidx[i] = n;
        c->order[n++] = i;
        progress = 1;
      }
    }
  }
  free(placed);
  for (int i = 0; i < c->nb; i++)
    if (c->owner[i] != i) /* a body welded to B0 (owner -1) has no compiled body: -1 */
      c->cidx[i] = c->owner[i] < 0 ? -1 : c->cidx[c->owner[i]];
  c->n = n;
  return FMB_OK;
}
