/* Error records: clearing, one-line formatting, status names. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "util/errors.h"

void fmb_error_clear(fmb_error *err) {
  if (!err)
    return;
  memset(err, 0, sizeof *err);
  err->status = FMB_OK;
  err->time = NAN;
}

/* "file:line: where: msg (t = ... s)", leaving out the parts that are empty. */
const char *fmb_error_format(const fmb_error *err, char *buf, size_t bufsz) {
  if (!buf || bufsz == 0)
    return buf;
  buf[0] = '\0';
  if (!err)
    return buf;
  size_t used = 0;
#define FMB_APPEND(...)                                                                            \
  do {                                                                                             \
    if (used < bufsz) {                                                                            \
      int n_ = snprintf(buf + used, bufsz - used, __VA_ARGS__);                                    \
      if (n_ > 0)                                                                                  \
        used += (size_t)n_;                                                                        \
    }                                                                                              \
  } while (0)
  if (err->file[0]) {
    if (err->line > 0)
      FMB_APPEND("%s:%d: ", err->file, err->line);
    else
      FMB_APPEND("%s: ", err->file);
  }
  if (err->where[0])
    FMB_APPEND("%s: ", err->where);
  FMB_APPEND("%s", err->msg[0] ? err->msg : fmb_status_name(err->status));
  if (isfinite(err->time))
    FMB_APPEND(" (at t = %.6g s)", err->time);
#undef FMB_APPEND
  return buf;
}

const char *fmb_status_name(fmb_status s) {
  switch (s) {
  case FMB_OK:
    return "ok";
  case FMB_ERR_INPUT:
    return "input error";
  case FMB_ERR_NUMERIC:
    return "numerical error";
  case FMB_ERR_IO:
    return "I/O error";
  case FMB_ERR_INTERRUPTED:
    return "interrupted";
  case FMB_ERR_NOMEM:
    return "out of memory";
  }
  return "unknown status";
}

void fmb_copy_bounded(char *dst, size_t n, const char *src) {
  size_t k = strlen(src ? src : "");
  if (k >= n)
    k = n - 1;
  memcpy(dst, src ? src : "", k);
  dst[k] = '\0';
}

static void error_fill(fmb_error *err, fmb_status st, const char *file, int line, const char *where,
                       const char *fmt, va_list ap) {
  fmb_error_clear(err);
  err->status = st;
  fmb_copy_bounded(err->file, sizeof err->file, file);
  err->line = line;
  fmb_copy_bounded(err->where, sizeof err->where, where);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
}

fmb_status fmb_errorf(fmb_error *err, fmb_status st, const char *file, int line, const char *where,
                      const char *fmt, ...) {
  if (!err)
    return st;
  va_list ap;
  va_start(ap, fmt);
  error_fill(err, st, file, line, where, fmt, ap);
  va_end(ap);
  return st;
}

fmb_status fmb_errorf_errno(fmb_error *err, int e, const char *file, const char *where,
                            const char *fmt, ...) {
  if (!err)
    return FMB_ERR_IO;
  va_list ap;
  va_start(ap, fmt);
  error_fill(err, FMB_ERR_IO, file, 0, where, fmt, ap);
  va_end(ap);
  err->errnum = e;
  fmb_error_append(err, ": %s", strerror(e));
  return FMB_ERR_IO;
}

fmb_status fmb_errorf_at(fmb_error *err, fmb_status st, double t, const char *where,
                         const char *fmt, ...) {
  if (!err)
    return st;
  va_list ap;
  va_start(ap, fmt);
  error_fill(err, st, NULL, 0, where, fmt, ap);
  va_end(ap);
  err->time = t;
  return st;
}

void fmb_error_append(fmb_error *err, const char *fmt, ...) {
  if (!err)
    return;
  size_t u = strlen(err->msg);
  if (u + 1 >= sizeof err->msg)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg + u, sizeof err->msg - u, fmt, ap);
  va_end(ap);
}
