/* The URDF reader's name table (internal; urdf_names.c): link and joint names to their
 * indices, so that a file of n links and joints is read in O(n). */
#ifndef FLEXMB_IO_URDF_NAMES_H
#define FLEXMB_IO_URDF_NAMES_H

#include <stddef.h>
#include <stdint.h>

/* Names to indices (links, joints) in a hash table, O(1) on average. The table
 * keeps the key pointers, which must outlive it. A zeroed table is an empty one. */
typedef struct urdf_names {
  size_t cap, n; /* slots (a power of two), names held */
  uint64_t seed;
  struct {
    const char *key;
    int value;
  } * slot;
} urdf_names;
/* An empty table sized for n names (it grows past them); -1 if out of memory. */
int urdf_names_init(urdf_names *t, int n);
void urdf_names_free(urdf_names *t);
/* The value of name, -1 if it is not in the table. */
int urdf_names_find(const urdf_names *t, const char *name);
/* Add name -> value (value >= 0): -1 when added, the value already held when the name is in
 * the table (nothing changes), -2 if out of memory. */
int urdf_names_add(urdf_names *t, const char *name, int value);

#endif
