/* "Did you mean": optimal string alignment distance (Levenshtein with transpositions of
 * neighbouring characters), on two rows of a bounded table. */
#include <string.h>

#include "util/suggest.h"

#define FMB_SUGGEST_MAXLEN 128

int fmbi_edit_distance(const char *a, const char *b, int cap) {
  size_t na = strlen(a), nb = strlen(b);
  if (na > FMB_SUGGEST_MAXLEN || nb > FMB_SUGGEST_MAXLEN)
    return cap + 1;
  if ((na > nb ? na - nb : nb - na) > (size_t)cap)
    return cap + 1;
  int prev2[FMB_SUGGEST_MAXLEN + 1], prev[FMB_SUGGEST_MAXLEN + 1], cur[FMB_SUGGEST_MAXLEN + 1];
  for (size_t j = 0; j <= nb; j++)
    prev[j] = (int)j;
  for (size_t i = 1; i <= na; i++) {
    cur[0] = (int)i;
    for (size_t j = 1; j <= nb; j++) {
      int sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
      int del = prev[j] + 1, ins = cur[j - 1] + 1;
      int v = sub < del ? sub : del;
      v = v < ins ? v : ins;
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && prev2[j - 2] + 1 < v)
        v = prev2[j - 2] + 1;
      cur[j] = v;
    }
    memcpy(prev2, prev, sizeof(int) * (nb + 1));
    memcpy(prev, cur, sizeof(int) * (nb + 1));
  }
  return prev[nb] > cap ? cap + 1 : prev[nb];
}

const char *fmb_suggest(const char *name, const char *(*next)(int i, void *user), void *user) {
  size_t len = strlen(name);
  int cap = len <= 4 ? 1 : (len <= 8 ? 2 : 3), best = cap + 1;
  const char *pick = NULL, *c;
  for (int i = 0; (c = next(i, user)) != NULL; i++) {
    int d = fmbi_edit_distance(name, c, cap);
    if (d < best && d > 0)
      best = d, pick = c;
  }
  return pick;
}

static const char *list_next(int i, void *user) {
  return ((const char *const *)user)[i];
}

const char *fmb_suggest_list(const char *name, const char *const *names) {
  return fmb_suggest(name, list_next, (void *)names);
}
