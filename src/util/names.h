/* A name table (internal; names.c): names to their indices (a URDF file's links, joints and
 * materials; a model's bodies and hinges in the compiler), so that n names are looked up in
 * O(n) rather than O(n^2). */
#ifndef FLEXMB_UTIL_NAMES_H
#define FLEXMB_UTIL_NAMES_H

#include <stddef.h>
#include <stdint.h>

/* Names to indices in a hash table, O(1) on average. The table
 * keeps the key pointers, which must outlive it. A zeroed table is an empty one. */
typedef struct fmbi_names {
  size_t cap, n; /* slots (a power of two), names held */
  uint64_t seed;
  struct {
    const char *key;
    int value;
  } * slot;
} fmbi_names;
/* An empty table sized for n names (it grows past them); -1 if out of memory. */
int fmbi_names_init(fmbi_names *t, int n);
void fmbi_names_free(fmbi_names *t);
/* The value of name, -1 if it is not in the table. */
int fmbi_names_find(const fmbi_names *t, const char *name);
/* Add name -> value (value >= 0): -1 when added, the value already held when the name is in
 * the table (nothing changes), -2 if out of memory. */
int fmbi_names_add(fmbi_names *t, const char *name, int value);

#endif
