/* "Did you mean": the closest of a set of names to a misspelt one (internal). */
#ifndef FLEXMB_UTIL_SUGGEST_H
#define FLEXMB_UTIL_SUGGEST_H

#include <stddef.h>

/* Edit distance (insertions, deletions, substitutions, transpositions of neighbours) between
 * a and b, capped at cap + 1. */
int fmb_edit_distance(const char *a, const char *b, int cap);

/* The candidate closest to name if it is close enough to be a likely misspelling (distance at
 * most 1 for names of up to 4 characters, 2 up to 8, 3 beyond), else NULL. next(i, user)
 * returns candidate i, NULL past the last one. */
const char *fmb_suggest(const char *name, const char *(*next)(int i, void *user), void *user);

/* The same over a NULL-terminated array of names. */
const char *fmb_suggest_list(const char *name, const char *const *names);

#endif
