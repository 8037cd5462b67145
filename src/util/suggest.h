/* "Did you mean": the closest of a set of names to a misspelt one (internal; fmb_suggest and
 * fmb_suggest_list are public: flexmb/error.h). */
#ifndef FLEXMB_UTIL_SUGGEST_H
#define FLEXMB_UTIL_SUGGEST_H

#include <stddef.h>

#include "flexmb/error.h" /* fmb_suggest, fmb_suggest_list */

/* Edit distance (insertions, deletions, substitutions, transpositions of neighbours) between
 * a and b, capped at cap + 1. */
int fmbi_edit_distance(const char *a, const char *b, int cap);

#endif
