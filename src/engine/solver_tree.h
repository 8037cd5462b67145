/* Tree-sparse L^T D L with precomputed ancestor lists (internal). */
#ifndef FLEXMB_SOLVER_TREE_H
#define FLEXMB_SOLVER_TREE_H

#include "flexmb/flexmb.h"

/* anc[anc_off[k] .. anc_off[k+1]-1]: ancestors of coordinate k, nearest first. H: n*n. */
fmb_status fmbi_tree_ldl_solve(int n, const int *anc_off, const int *anc, const double *A,
                               const double *b, double *x, double *H);

#endif
