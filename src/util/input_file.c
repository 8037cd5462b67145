/* Bounded, regular-file-only input files (input_file.h). */
#include "util/input_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "util/errors.h"

static const char *kind_of(mode_t m) {
  return S_ISCHR(m)    ? "character device"
         : S_ISBLK(m)  ? "block device"
         : S_ISFIFO(m) ? "FIFO (named pipe)"
         : S_ISSOCK(m) ? "socket"
                       : "special file";
}

/* "1073741824 bytes (1 GiB)" */
static void size_text(uint64_t n, char *buf, size_t sz) {
  double d = (double)n;
  if (n >= (uint64_t)1 << 30)
    snprintf(buf, sz, "%llu bytes (%.4g GiB)", (unsigned long long)n, d / (double)(1 << 30));
  else if (n >= (uint64_t)1 << 20)
    snprintf(buf, sz, "%llu bytes (%.4g MiB)", (unsigned long long)n, d / (double)(1 << 20));
  else
    snprintf(buf, sz, "%llu bytes", (unsigned long long)n);
}

/* A limit: "256 MiB", "4 GiB" or "11 bytes" */
static void limit_text(uint64_t n, char *buf, size_t sz) {
  if (n >= (uint64_t)1 << 30 && n % ((uint64_t)1 << 30) == 0)
    snprintf(buf, sz, "%llu GiB", (unsigned long long)(n >> 30));
  else if (n >= (uint64_t)1 << 20 && n % ((uint64_t)1 << 20) == 0)
    snprintf(buf, sz, "%llu MiB", (unsigned long long)(n >> 20));
  else
    snprintf(buf, sz, "%llu bytes", (unsigned long long)n);
}

static fmb_status refuse_size(const char *path, uint64_t n, uint64_t max_bytes, const char *what,
                              fmb_error *err) {
  char s[64], l[64];
  size_text(n, s, sizeof s);
  limit_text(max_bytes, l, sizeof l);
  char name[1100];
  if (what)
    snprintf(name, sizeof name, "%s", what);
  else
    snprintf(name, sizeof name, "'%s'", path);
  return fmb_errorf(err, FMB_ERR_INPUT, path, 0, NULL,
                    "%s is %s: more than the %s flexmb reads from a file of its kind", name, s, l);
}

/* A directory, a non-regular file or one too large: refused; else FMB_OK */
static fmb_status check_stat(const char *path, const struct stat *sb, uint64_t max_bytes,
                             const char *what, fmb_error *err) {
  if (S_ISDIR(sb->st_mode))
    return fmbi_errorf_errno(err, EISDIR, path, NULL, "cannot read %s", what ? what : "it");
  if (!S_ISREG(sb->st_mode)) {
    char name[1100];
    if (what)
      snprintf(name, sizeof name, "%s", what);
    else
      snprintf(name, sizeof name, "'%s'", path);
    return fmb_errorf(err, FMB_ERR_INPUT, path, 0, NULL,
                      "%s is a %s, not a regular file: flexmb reads its inputs from regular files "
                      "only",
                      name, kind_of(sb->st_mode));
  }
  if ((uint64_t)sb->st_size > max_bytes)
    return refuse_size(path, (uint64_t)sb->st_size, max_bytes, what, err);
  return FMB_OK;
}

int fmbi_input_open(const char *path, uint64_t max_bytes, const char *what, fmb_error *err) {
  struct stat sb;
  /* stat first: a device or a FIFO is refused without being opened at all */
  if (stat(path, &sb) != 0)
    return fmbi_errorf_errno(err, errno, path, NULL, "cannot open %s", what ? what : "file"), -1;
  if (check_stat(path, &sb, max_bytes, what, err))
    return -1;
  /* O_NONBLOCK: if the name became a FIFO since, the open does not wait for a writer */
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0)
    return fmbi_errorf_errno(err, errno, path, NULL, "cannot open %s", what ? what : "file"), -1;
  if (fstat(fd, &sb) != 0) {
    int e = errno;
    close(fd);
    return fmbi_errorf_errno(err, e, path, NULL, "cannot read %s", what ? what : "it"), -1;
  }
  if (check_stat(path, &sb, max_bytes, what, err)) {
    close(fd);
    return -1;
  }
  int fl = fcntl(fd, F_GETFL);
  if (fl >= 0)
    (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  return fd;
}

FILE *fmb_input_fopen(const char *path, uint64_t max_bytes, const char *what, fmb_error *err) {
  int fd = fmbi_input_open(path, max_bytes, what, err);
  if (fd < 0)
    return NULL;
  FILE *fp = fdopen(fd, "rb");
  if (!fp) {
    int e = errno;
    close(fd);
    fmbi_errorf_errno(err, e, path, NULL, "cannot read %s", what ? what : "it");
  }
  return fp;
}

fmb_status fmbi_input_check(const char *path, uint64_t max_bytes, const char *what,
                            fmb_error *err) {
  int fd = fmbi_input_open(path, max_bytes, what, err);
  if (fd < 0)
    return err ? err->status : FMB_ERR_INPUT;
  close(fd);
  return FMB_OK;
}

fmb_status fmbi_input_read(const char *path, uint64_t max_bytes, const char *what, char **text,
                           size_t *len, fmb_error *err) {
  *text = NULL;
  *len = 0;
  int fd = fmbi_input_open(path, max_bytes, what, err);
  if (fd < 0)
    return err ? err->status : FMB_ERR_INPUT;
  char *buf = NULL;
  size_t cap = 0, n = 0;
  fmb_status st = FMB_OK;
  for (;;) {
    if (n + 65536 + 1 > cap) {
      size_t nc = cap ? 2 * cap : 65536 + 1;
      char *b = realloc(buf, nc);
      if (!b) {
        st = fmb_errorf(err, FMB_ERR_NOMEM, path, 0, NULL, "out of memory reading the file");
        break;
      }
      buf = b, cap = nc;
    }
    ssize_t got = read(fd, buf + n, 65536);
    if (got < 0 && errno == EINTR)
      continue;
    if (got < 0) {
      st = fmbi_errorf_errno(err, errno, path, NULL, "cannot read %s", what ? what : "it");
      break;
    }
    if (got == 0)
      break;
    n += (size_t)got;
    if ((uint64_t)n > max_bytes) { /* it grew since it was opened */
      st = refuse_size(path, (uint64_t)n, max_bytes, what, err);
      break;
    }
  }
  close(fd);
  if (st) {
    free(buf);
    return st;
  }
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return FMB_OK;
}

fmb_status fmbi_input_locate(fmb_error *err, const char *file, int line, const char *where) {
  if (!err)
    return FMB_ERR_INPUT;
  fmbi_copy_bounded(err->file, sizeof err->file, file);
  err->line = line;
  fmbi_copy_bounded(err->where, sizeof err->where, where);
  return err->status;
}
