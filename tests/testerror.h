/* The check of a failed load, shared by the loader tests: the status, the file named, the
 * line, and words of the message (or of the where field). */
#ifndef FLEXMB_TESTERROR_H
#define FLEXMB_TESTERROR_H
#include <stdio.h>
#include <string.h>

#include "flexmb/flexmb.h"
#include "testutil.h"

static inline void check_error(const fmb_error *e, fmb_status st, const char *file, int line,
                               const char *words) {
  char buf[2048];
  int ok = e->status == st && strstr(e->file, file) && e->line == line &&
           (strstr(e->msg, words) || strstr(e->where, words));
  CHECK(e->status == st);
  CHECK(strstr(e->file, file) != NULL);
  CHECK(e->line == line);
  CHECK(strstr(e->msg, words) != NULL || strstr(e->where, words) != NULL);
  if (!ok)
    fprintf(stderr, "  expected %s:%d '%s', got: %s\n", file, line, words,
            fmb_error_format(e, buf, sizeof buf));
}

#endif
