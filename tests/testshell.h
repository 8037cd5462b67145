/* Helpers of the tests that run the CLI: a shell command with its output captured, and small
 * input files written from a string. */
#ifndef FLEXMB_TESTSHELL_H
#define FLEXMB_TESTSHELL_H
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>

/* Run cmd with stdout and stderr into the file capture (one per test program: the tests run
 * in parallel in one directory). out (NULL: not wanted) gets what it printed, truncated to
 * outsz bytes. Returns the exit code, -1 if the command did not exit. */
static inline int tu_sh(const char *cmd, const char *capture, char *out, size_t outsz) {
  static char full[20000];
  snprintf(full, sizeof full, "%s > %s 2>&1", cmd, capture);
  int rc = system(full);
  if (out) {
    FILE *fp = fopen(capture, "r");
    size_t n = fp ? fread(out, 1, outsz - 1, fp) : 0;
    out[n] = '\0';
    if (fp)
      fclose(fp);
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static inline void tu_write_file(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  fputs(text, fp);
  fclose(fp);
}

#endif
