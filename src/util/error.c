/* Error records: clearing, one-line formatting, status names, the rule for unreadable files. */
#define _POSIX_C_SOURCE 200809L /* stat, access */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

void fmbi_copy_bounded(char *dst, size_t n, const char *src) {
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
  fmbi_copy_bounded(err->file, sizeof err->file, file);
  err->line = line;
  fmbi_copy_bounded(err->where, sizeof err->where, where);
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

fmb_status fmbi_errorf_errno(fmb_error *err, int e, const char *file, const char *where,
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

fmb_status fmbi_errorf_at(fmb_error *err, fmb_status st, double t, const char *where,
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

/* The errno values that say a file cannot be read: absent, a directory, not allowed, ... */
static const int unreadable_errnos[] = {ENOENT, ENOTDIR,      EISDIR, EACCES, EPERM,
                                        ELOOP,  ENAMETOOLONG, EIO,    ENXIO};
#define N_UNREADABLE (int)(sizeof unreadable_errnos / sizeof unreadable_errnos[0])

static int is_unreadable_errno(int e) {
  for (int k = 0; k < N_UNREADABLE; k++)
    if (e == unreadable_errnos[k])
      return 1;
  return 0;
}

/* errno's value when path cannot be read as a file now (a directory is EISDIR), else 0.
 * Nothing is opened (a device or a FIFO is only looked at). */
static int cannot_read(const char *path) {
  struct stat sb;
  int e = stat(path, &sb) != 0      ? errno
          : S_ISDIR(sb.st_mode)     ? EISDIR
          : access(path, R_OK) != 0 ? errno
                                    : 0;
  return is_unreadable_errno(e) ? e : 0;
}

/* A path quoted after "cannot open" or "cannot read" in msg that cannot be read, as written
 * and relative to the folder of file (a loader quotes either form): its errno, else 0. */
static int quoted_cause(const char *msg, const char *file) {
  static const char *const phrases[] = {"cannot open ", "cannot read "};
  for (int k = 0; k < 2; k++)
    for (const char *p = strstr(msg, phrases[k]); p; p = strstr(p + 1, phrases[k])) {
      const char *q = strchr(p, '\''), *end = q ? strchr(q + 1, '\'') : NULL;
      if (!end || q - p > 48 || end == q + 1 || (size_t)(end - q) >= FMB_PATH_MAX ||
          !strncmp(end + 1, " for writing", 12))
        continue; /* no quoted path close after the phrase, or an output's */
      char path[FMB_PATH_MAX], joined[2 * FMB_PATH_MAX];
      snprintf(path, sizeof path, "%.*s", (int)(end - q - 1), q + 1);
      const char *slash = file ? strrchr(file, '/') : NULL;
      int e = cannot_read(path);
      if (e && path[0] != '/' && slash) {
        snprintf(joined, sizeof joined, "%.*s/%s", (int)(slash - file), file, path);
        e = cannot_read(joined) ? e : 0;
      }
      if (e)
        return e;
    }
  return 0;
}

/* The errno of an unreadable file whose text msg gives after a colon, else 0. */
static int stated_cause(const char *msg) {
  for (int k = 0; k < N_UNREADABLE; k++) {
    char t[128];
    snprintf(t, sizeof t, ": %s", strerror(unreadable_errnos[k]));
    if (strstr(msg, t))
      return unreadable_errnos[k];
  }
  return 0;
}

fmb_status fmb_error_classify(fmb_error *err) {
  if (!err)
    return FMB_OK;
  if (err->errnum && (err->status == FMB_ERR_INPUT || err->status == FMB_ERR_IO)) {
    err->status = FMB_ERR_IO;
    if (!strstr(err->msg, strerror(err->errnum)))
      fmb_error_append(err, ": %s", strerror(err->errnum));
    return err->status;
  }
  if (err->status != FMB_ERR_INPUT)
    return err->status;
  int e = quoted_cause(err->msg, err->file);
  if (e && !strstr(err->msg, strerror(e))) /* the loader did not say why: errno's text does */
    fmb_error_append(err, ": %s", strerror(e));
  if (!e)
    e = stated_cause(err->msg);
  if (e)
    err->status = FMB_ERR_IO, err->errnum = e;
  return err->status;
}
