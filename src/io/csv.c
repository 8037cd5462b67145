/* CSV text helpers shared by the readers and the run's writers. */
#include <ctype.h>
#include <string.h>

#include "io/csv.h"

void fmb_csv_write_header(FILE *fp, const char (*names)[FMB_NAME_MAX], int n) {
  for (int k = 0; k < n; k++)
    fprintf(fp, k ? ",%s" : "%s", names[k]);
  fputc('\n', fp);
}

char *fmb_csv_trim(char *s) {
  while (isspace((unsigned char)*s))
    s++;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1]))
    s[--n] = '\0';
  if (n >= 2 && s[0] == '"' && s[n - 1] == '"') {
    s[n - 1] = '\0';
    s++;
  }
  return s;
}
