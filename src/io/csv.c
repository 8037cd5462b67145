/* CSV text helpers shared by the readers and the run's writers. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "util/errors.h"
#include "util/input_file.h"

void fmbi_csv_write_header(FILE *fp, const char (*names)[FMB_NAME_MAX], int n) {
  for (int k = 0; k < n; k++)
    fprintf(fp, k ? ",%s" : "%s", names[k]);
  fputc('\n', fp);
}

char *fmbi_csv_trim(char *s) {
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

fmb_status fmbi_csv_read_text(const char *path, size_t max_bytes, char **text, size_t *len,
                              fmb_error *err) {
  *text = NULL;
  *len = 0;
  char *buf = NULL;
  size_t n = 0;
  fmb_status st = fmbi_input_read(path, max_bytes, NULL, &buf, &n, err);
  if (st)
    return st;
  const char *nul = memchr(buf, '\0', n);
  if (nul) {
    size_t at = (size_t)(nul - buf), bol = 0;
    int line = 1;
    for (size_t i = 0; i < at; i++)
      if (buf[i] == '\n')
        line++, bol = i + 1;
    st = fmb_errorf(err, FMB_ERR_INPUT, path, line, NULL,
                    "NUL byte at byte offset %zu (column %zu): a CSV file is text", at,
                    at - bol + 1);
  }
  if (st) {
    free(buf);
    *text = NULL;
    *len = 0;
    return st;
  }
  *text = buf;
  *len = n;
  return FMB_OK;
}
