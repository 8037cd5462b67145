/* Fill-reducing ordering of a structure's A = K - sigma M (docs/fe_modal.md §11): METIS
 * nested dissection on the node graph, expanded to the DOFs.
 *
 * The reduced DOFs of a node are consecutive (constraints() numbers them node by node), and
 * every DOF of a node couples to every DOF of its element neighbours, so the node graph
 * carries the whole sparsity structure with 1/36 of the edges. Nested dissection of that
 * graph (METIS_NodeND through cholmod_metis) gives a smaller factor than AMD's on a shell
 * mesh (2-D graph: nested dissection's fill is O(n log n); docs/performance.md: 24 M entries
 * against 35 M, a third of the flops, on the benchmark plate), keeps each node's DOFs
 * together, and analyzes in 0.18 s against 0.9 s for METIS on the DOF graph. Without METIS
 * (a CHOLMOD built without its Partition module returns FALSE) the caller falls back to
 * CHOLMOD's AMD.
 */
#include <stdlib.h>
#include <string.h>

#include "fe_internal.h"
#include "structure.h"

/* The node of each reduced DOF (dnode[n_dof]) and the first DOF of each node with DOFs
 * (first[n_gn + 1]); returns n_gn */
static int dof_nodes(const fe_sasm *a, int *dnode, int *first) {
  int ng = 0;
  for (int n = 0; n < a->m->n_nodes; n++) {
    int any = 0;
    for (int k = 0; k < 6; k++)
      if (a->dof[6 * n + k] >= 0) {
        if (!any)
          first[ng] = a->dof[6 * n + k];
        dnode[a->dof[6 * n + k]] = ng;
        any = 1;
      }
    ng += any;
  }
  first[ng] = a->n_dof;
  return ng;
}

/* The upper node graph of the upper pattern of A: node I in column J when some DOF of I
 * couples to one of J, I < J (each pair once: mark[I] = J while column J is built). Gp
 * NULL: count only. Returns the number of entries. */
static size_t node_graph(const cholmod_sparse *A, const int *dnode, const int *first, int ng,
                         int *mark, int *Gp, int *Gi) {
  const int *Ap = A->p, *Ai = A->i;
  size_t cnt = 0;
  for (int I = 0; I < ng; I++)
    mark[I] = -1;
  for (int J = 0; J < ng; J++) {
    if (Gp)
      Gp[J] = (int)cnt;
    for (int j = first[J]; j < first[J + 1]; j++)
      for (int q = Ap[j]; q < Ap[j + 1]; q++) {
        int I = dnode[Ai[q]];
        if (I < J && mark[I] != J) {
          mark[I] = J;
          if (Gi)
            Gi[cnt] = I;
          cnt++;
        }
      }
  }
  if (Gp)
    Gp[ng] = (int)cnt;
  return cnt;
}

/* perm[n_dof]: the DOF ordering (node order from METIS, each node's DOFs in their order).
 * Returns 0, or -1 when METIS is unavailable or out of memory (perm untouched). */
int fe_sasm_ordering(fe_sasm *a, int *perm) {
  int nd = a->n_dof;
  int *dnode = malloc(sizeof(int) * (size_t)nd);
  int *first = malloc(sizeof(int) * ((size_t)nd + 1));
  int *mark = malloc(sizeof(int) * ((size_t)nd + 1));
  int *nperm = malloc(sizeof(int) * ((size_t)nd + 1));
  int ok = dnode && first && mark && nperm;
  int ng = ok ? dof_nodes(a, dnode, first) : 0;
  size_t nnz = ok ? node_graph(a->A, dnode, first, ng, mark, NULL, NULL) : 0;
  cholmod_sparse *G = ok ? cholmod_allocate_sparse((size_t)ng, (size_t)ng, nnz > 0 ? nnz : 1, 0, 1,
                                                   1, CHOLMOD_PATTERN, &a->cc)
                         : NULL;
  if (G) {
    node_graph(a->A, dnode, first, ng, mark, G->p, G->i);
    ok = cholmod_metis(G, NULL, 0, 1, nperm, &a->cc);
  }
  ok = ok && G;
  for (int r = 0, q = 0; ok && r < ng; r++)
    for (int d = first[nperm[r]]; d < first[nperm[r] + 1]; d++)
      perm[q++] = d;
  cholmod_free_sparse(&G, &a->cc);
  free(dnode), free(first), free(mark), free(nperm);
  return ok ? 0 : -1;
}
