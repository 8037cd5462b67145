/* Output files: targets judged by lstat, inputs and the command's other outputs refused, the
 * file written beside its target and renamed onto a regular file or nothing. */
#include "util/output_file.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "util/errors.h"

#ifndef O_CLOEXEC
#define O_CLOEXEC 0
#endif

fmb_file_list *fmb_file_list_new(void) {
  return calloc(1, sizeof(fmb_file_list));
}

void fmb_file_list_free(fmb_file_list *l) {
  if (!l)
    return;
  free(l->e);
  free(l);
}

int fmb_file_list_add(fmb_file_list *l, const char *path, const char *what) {
  if (!l || !path || !path[0])
    return 0;
  for (int k = 0; k < l->n; k++)
    if (!strcmp(l->e[k].path, path))
      return 0;
  if (l->n == l->cap) {
    int cap = l->cap ? 2 * l->cap : 8;
    fmb_file_entry *e = realloc(l->e, sizeof *e * (size_t)cap);
    if (!e)
      return -1;
    l->e = e, l->cap = cap;
  }
  fmbi_copy_bounded(l->e[l->n].path, sizeof l->e[l->n].path, path);
  l->e[l->n++].what = what ? what : "a file";
  return 0;
}

int fmb_file_list_extend(fmb_file_list *l, const fmb_file_list *from) {
  for (int k = 0; from && k < from->n; k++)
    if (fmb_file_list_add(l, from->e[k].path, from->e[k].what) != 0)
      return -1;
  return 0;
}

/* path with its folder resolved (realpath of the folder, then the last name), into buf; the
 * path itself when the folder cannot be resolved. */
static void resolved_name(const char *path, char *buf, size_t n) {
  char dir[PATH_MAX], real[PATH_MAX];
  const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
  if (slash) {
    size_t len = (size_t)(slash - path);
    if (len == 0)
      len = 1; /* "/x" */
    if (len >= sizeof dir) {
      fmbi_copy_bounded(buf, n, path);
      return;
    }
    memcpy(dir, path, len);
    dir[len] = '\0';
  } else {
    snprintf(dir, sizeof dir, ".");
  }
  if (!realpath(dir, real))
    fmbi_copy_bounded(buf, n, path);
  else
    snprintf(buf, n, "%s/%s", strcmp(real, "/") ? real : "", base);
}

int fmbi_same_file(const char *a, const char *b) {
  if (!a || !b || !a[0] || !b[0])
    return 0;
  struct stat sa, sb;
  int ea = stat(a, &sa) == 0, eb = stat(b, &sb) == 0;
  if (ea && eb)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) /* one exists: not the same unless a dangling link names the other */
    return 0;
  char ra[PATH_MAX + 256], rb[PATH_MAX + 256];
  resolved_name(a, ra, sizeof ra);
  resolved_name(b, rb, sizeof rb);
  return !strcmp(ra, rb);
}

const fmb_file_entry *fmbi_file_list_find(const fmb_file_list *l, const char *path) {
  for (int k = 0; l && k < l->n; k++)
    if (fmbi_same_file(l->e[k].path, path))
      return &l->e[k];
  return NULL;
}

static const char *mode_kind(mode_t m) {
  if (S_ISREG(m))
    return "";
  if (S_ISLNK(m))
    return "a symbolic link";
  if (S_ISDIR(m))
    return "a directory";
  if (S_ISCHR(m))
    return "a character device";
  if (S_ISBLK(m))
    return "a block device";
  if (S_ISFIFO(m))
    return "a FIFO (named pipe)";
  if (S_ISSOCK(m))
    return "a socket";
  return "a special file";
}

const char *fmbi_path_kind(const char *path) {
  struct stat s;
  return lstat(path, &s) == 0 ? mode_kind(s.st_mode) : NULL;
}

/* Refuse a target that exists and is not a regular file. */
static fmb_status check_regular(const char *path, const char *option, fmb_error *err) {
  const char *kind = fmbi_path_kind(path);
  if (!kind || !kind[0])
    return FMB_OK;
  if (!strcmp(kind, "a symbolic link")) {
    char to[FMB_PATH_MAX];
    ssize_t n = readlink(path, to, sizeof to - 1);
    to[n > 0 ? n : 0] = '\0';
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                      "'%s' is a symbolic link (to '%s'): flexmb never writes through a link; "
                      "name the file itself or another output",
                      path, to);
  }
  return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                    "'%s' is %s, not a regular file: flexmb writes only regular files", path, kind);
}

/* The folder path is written into exists, is a directory and may be written (so that a
 * command fails before its work, not when it writes): FMB_ERR_IO with errno's text. */
static fmb_status check_folder(const char *path, const char *option, fmb_error *err) {
  char dir[FMB_PATH_MAX];
  fmbi_copy_bounded(dir, sizeof dir, path);
  char *slash = strrchr(dir, '/');
  if (!slash)
    snprintf(dir, sizeof dir, ".");
  else
    slash[slash == dir ? 1 : 0] = '\0';
  struct stat sb;
  int e = stat(dir, &sb) != 0 ? errno : !S_ISDIR(sb.st_mode) ? ENOTDIR : 0;
  if (!e && access(dir, W_OK | X_OK) != 0)
    e = errno;
  if (e)
    return fmbi_errorf_errno(err, e, path, option, "cannot write it in the folder '%s'", dir);
  return FMB_OK;
}

fmb_status fmb_output_check(const char *path, const char *option, const fmb_file_list *inputs,
                            const fmb_file_list *outputs, fmb_error *err) {
  if (!path || !path[0])
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option, "empty output file name");
  if (strlen(path) >= FMB_PATH_MAX)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                      "the output file name is too long (at most %d characters)", FMB_PATH_MAX - 1);
  fmb_status st = check_regular(path, option, err);
  if (st == FMB_OK)
    st = check_folder(path, option, err);
  if (st != FMB_OK)
    return st;
  const fmb_file_entry *in = fmbi_file_list_find(inputs, path);
  if (in)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                      "'%s' is %s ('%s'), which this command reads: flexmb never writes over an "
                      "input; choose another output name",
                      path, in->what, in->path);
  for (int k = 0; outputs && k < outputs->n; k++)
    if (strcmp(outputs->e[k].path, path) && fmbi_same_file(outputs->e[k].path, path))
      return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                        "'%s' is also %s this command writes ('%s'): choose another output name",
                        path, outputs->e[k].what, outputs->e[k].path);
  return FMB_OK;
}

fmb_status fmb_output_distinct(const char *const *paths, const char *const *options, int n,
                               fmb_error *err) {
  for (int b = 1; b < n; b++)
    for (int a = 0; a < b; a++)
      if (paths[a] && paths[b] &&
          (!strcmp(paths[a], paths[b]) || fmbi_same_file(paths[a], paths[b])))
        return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, options[b],
                          "'%s' (%s) and '%s' (%s) are the same file: each output of a command "
                          "needs its own name",
                          paths[b], options[b], paths[a], options[a]);
  return FMB_OK;
}

fmb_status fmbi_output_dir(const char *dir, const char *option, int create, fmb_error *err) {
  if (!dir || !dir[0])
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option, "empty output folder name");
  char p[FMB_PATH_MAX];
  if (strlen(dir) >= sizeof p)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                      "the output folder name is too long (at most %d characters)",
                      FMB_PATH_MAX - 1);
  fmbi_copy_bounded(p, sizeof p, dir);
  size_t len = strlen(p);
  while (len > 1 && p[len - 1] == '/') /* "out/" is the folder out */
    p[--len] = '\0';
  const char *kind = fmbi_path_kind(p);
  if (kind && strcmp(kind, "a directory"))
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                      "'%s' is %s, not a directory: the output folder must be a directory or "
                      "not exist yet",
                      dir, kind[0] ? kind : "a regular file");
  if (kind || !create)
    return FMB_OK;
  for (char *s = p + 1; *s; s++) /* the parents first */
    if (*s == '/') {
      *s = '\0';
      if (mkdir(p, 0777) != 0 && errno != EEXIST)
        return fmbi_errorf_errno(err, errno, dir, option, "cannot create the folder '%s'", p);
      *s = '/';
    }
  if (mkdir(p, 0777) != 0 && errno != EEXIST)
    return fmbi_errorf_errno(err, errno, dir, option, "cannot create the folder '%s'", dir);
  kind = fmbi_path_kind(p);
  if (!kind || strcmp(kind, "a directory")) /* made by someone else in between */
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option, "'%s' is not a directory", dir);
  return FMB_OK;
}

/* Open name for writing without following a link or blocking on a FIFO; excl: a new file. */
int fmbi_output_open_fd(const char *name, int mode) {
  int excl = mode == FMB_OUTPUT_NEW;
  int fd = open(
      name, O_WRONLY | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | (excl ? O_EXCL : 0), 0666);
  if (fd < 0)
    return -1;
  struct stat s;
  if (fstat(fd, &s) != 0 || !S_ISREG(s.st_mode)) {
    int e = errno;
    close(fd);
    errno = S_ISREG(s.st_mode) ? e : EINVAL;
    return -2;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) { /* another process writes it: leave it whole */
    close(fd);
    errno = EWOULDBLOCK;
    return -3;
  }
  int fl = fcntl(fd, F_GETFL);
  if (fl != -1)
    fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  if (mode != FMB_OUTPUT_KEEP && ftruncate(fd, 0) != 0) {
    int e = errno;
    close(fd);
    errno = e;
    return -1;
  }
  return fd;
}

fmb_status fmb_output_create(fmb_output *o, const char *path, const char *option, fmb_error *err) {
  memset(o, 0, sizeof *o);
  fmb_status st = fmb_output_check(path, option, NULL, NULL, err);
  return st == FMB_OK ? fmb_output_open(o, path, NULL, option, err) : st;
}

fmb_status fmb_output_open(fmb_output *o, const char *path, const char *tmp, const char *option,
                           fmb_error *err) {
  memset(o, 0, sizeof *o);
  o->option = option;
  fmbi_copy_bounded(o->path, sizeof o->path, path);
  int fd = -1;
  if (tmp) {
    fmb_status st = check_regular(tmp, option, err);
    if (st != FMB_OK)
      return st;
    fmbi_copy_bounded(o->tmp, sizeof o->tmp, tmp);
    fd = fmbi_output_open_fd(o->tmp, FMB_OUTPUT_EMPTY);
  } else {
    /* a name of this process and this output object (no counter shared by threads) */
    unsigned id = (unsigned)((uintptr_t)o >> 4);
    for (int attempt = 0; attempt < 100; attempt++) {
      snprintf(o->tmp, sizeof o->tmp, "%s.%ld-%u.tmp", path, (long)getpid(),
               id + (unsigned)attempt);
      if ((fd = fmbi_output_open_fd(o->tmp, FMB_OUTPUT_NEW)) >= 0 || errno != EEXIST)
        break;
    }
  }
  if (fd == -2)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                      "'%s' is not a regular file: flexmb writes only regular files", o->tmp);
  if (fd == -3)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, option,
                      "'%s' is being written by another process (a second flexmb with the same "
                      "output, or started by mpirun as several processes): choose another output "
                      "name",
                      o->tmp);
  if (fd < 0)
    return fmbi_errorf_errno(err, errno, o->tmp, option, "cannot open '%s' for writing", o->tmp);
  if (!(o->fp = fdopen(fd, "w"))) {
    int e = errno;
    close(fd);
    unlink(o->tmp);
    return fmbi_errorf_errno(err, e, o->tmp, option, "cannot open '%s' for writing", o->tmp);
  }
  o->tmp_ours = !tmp;
  return FMB_OK;
}

fmb_status fmbi_output_close(fmb_output *o, fmb_error *err) {
  if (!o->fp)
    return FMB_OK;
  errno = 0;
  int bad = ferror(o->fp), e = errno;
  if (fflush(o->fp) != 0)
    bad = 1, e = errno;
  if (fclose(o->fp) != 0 && !bad)
    bad = 1, e = errno;
  o->fp = NULL;
  if (bad)
    return fmbi_errorf_errno(err, e ? e : EIO, o->tmp, o->option, "error writing '%s'", o->tmp);
  return FMB_OK;
}

int fmbi_output_remove_stale(const char *path) {
  struct stat s;
  return path && lstat(path, &s) == 0 && S_ISREG(s.st_mode) && unlink(path) == 0;
}

void fmb_output_discard(fmb_output *o) {
  fmbi_output_close(o, NULL);
  fmbi_output_remove_stale(o->tmp);
}

fmb_status fmbi_output_rename(const char *tmp, const char *path, const char *option,
                              fmb_error *err) {
  fmb_status st = check_regular(path, option, err); /* it may have changed since it was judged */
  if (st == FMB_OK && rename(tmp, path) != 0)
    st = fmbi_errorf_errno(err, errno, path, option, "cannot rename '%s' to '%s'", tmp, path);
  return st;
}

fmb_status fmb_output_commit(fmb_output *o, fmb_error *err) {
  fmb_status st = fmbi_output_close(o, err);
  if (st == FMB_OK)
    st = fmbi_output_rename(o->tmp, o->path, o->option, err);
  if (st != FMB_OK && o->tmp_ours)
    fmbi_output_remove_stale(o->tmp);
  return st;
}
