/* The name table (names.h): open addressing with linear probing, at most half full, so that
 * a lookup is O(1) on average and n names are looked up in O(n) (a linear search made a URDF
 * file of 20,000 links take half a minute). The hash (FNV-1a) is seeded
 * per table from its own address, so a file cannot be written to collide every name. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "util/names.h"

static uint64_t name_hash(const char *s, uint64_t seed) {
  uint64_t h = 1469598103934665603ull ^ seed;
  for (; *s; s++)
    h = (h ^ (unsigned char)*s) * 1099511628211ull;
  return h ^ (h >> 29);
}

int fmbi_names_init(fmbi_names *t, int n) {
  size_t cap = 16;
  while (cap < 2 * (size_t)(n > 0 ? n : 1))
    cap *= 2;
  t->slot = calloc(cap, sizeof *t->slot);
  t->cap = t->slot ? cap : 0;
  t->n = 0;
  t->seed = (uint64_t)(uintptr_t)t->slot * 0x9e3779b97f4a7c15ull;
  return t->slot ? 0 : -1;
}

void fmbi_names_free(fmbi_names *t) {
  free(t->slot);
  t->slot = NULL;
  t->cap = t->n = 0;
}

/* The slot of name: its own, or the empty one where it would go. */
static size_t find_slot(const fmbi_names *t, const char *name) {
  size_t i = (size_t)name_hash(name, t->seed) & (t->cap - 1);
  while (t->slot[i].key && strcmp(t->slot[i].key, name))
    i = (i + 1) & (t->cap - 1);
  return i;
}

int fmbi_names_find(const fmbi_names *t, const char *name) {
  if (!t->cap)
    return -1;
  size_t i = find_slot(t, name);
  return t->slot[i].key ? t->slot[i].value : -1;
}

int fmbi_names_add(fmbi_names *t, const char *name, int value) {
  if (2 * (t->n + 1) > t->cap) { /* keep it at most half full: rehash into twice the slots */
    fmbi_names bigger = {.cap = t->cap ? 2 * t->cap : 16};
    bigger.slot = calloc(bigger.cap, sizeof *bigger.slot);
    if (!bigger.slot)
      return -2;
    bigger.seed = t->seed;
    for (size_t k = 0; k < t->cap; k++)
      if (t->slot[k].key)
        bigger.slot[find_slot(&bigger, t->slot[k].key)] = t->slot[k];
    bigger.n = t->n;
    free(t->slot);
    *t = bigger;
  }
  size_t i = find_slot(t, name);
  if (t->slot[i].key)
    return t->slot[i].value;
  t->slot[i].key = name;
  t->slot[i].value = value;
  t->n++;
  return -1;
}
