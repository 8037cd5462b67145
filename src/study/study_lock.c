/* The lock of a sweep's output directory: DIR judged (a directory or nothing, never a
 * symbolic link nor one of the study's files), made, and DIR/.lock locked with flock for the
 * sweep's whole life, so that two sweeps never run the cases of one directory at once. The
 * kernel releases the lock when the holder ends, however it ends (a crash, SIGKILL): no stale
 * lock is ever left to clear by hand. The file stays, holding its last holder's pid. */
#define _GNU_SOURCE /* O_CLOEXEC, O_NOFOLLOW, flock, gethostname */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "study/study_internal.h"
#include "util/errors.h"
#include "util/output_file.h"

struct fmb_study_lock {
  int fd;
};

/* 1 when path is the file at sb (same device and inode). */
static int same_file(const char *path, const struct stat *sb) {
  struct stat o;
  return path && path[0] && stat(path, &o) == 0 && o.st_dev == sb->st_dev && o.st_ino == sb->st_ino;
}

/* DIR a directory, made when absent (with its parents): refused when it is one of the
 * study's files, or, as every command's output folder (util/output_file.h), a symbolic link or
 * anything but a directory (bad input); a folder that cannot be made is an I/O error. */
static fmb_status judge_dir(const fmb_study *st, const char *dir, fmb_error *err) {
  struct stat sb;
  if (st && lstat(dir, &sb) == 0 && !S_ISDIR(sb.st_mode) && !S_ISLNK(sb.st_mode) &&
      (same_file(st->file, &sb) || same_file(st->scenario, &sb)))
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "-o",
                      "'%s' is %s, an input of the sweep: give a new directory", dir,
                      same_file(st->file, &sb) ? "the study file itself" : "the study's scenario");
  return fmbi_output_dir(dir, "-o", 1, err);
}

/* The holder's "pid PID on HOST", written in the lock file, into buf ("" when unknown). */
static void holder(int fd, char *buf, size_t n) {
  char text[160];
  ssize_t got = pread(fd, text, sizeof text - 1, 0);
  text[got > 0 ? got : 0] = '\0';
  text[strcspn(text, "\r\n")] = '\0';
  long pid = 0;
  char host[128] = "";
  buf[0] = '\0';
  if (sscanf(text, "%ld %127s", &pid, host) >= 1 && pid > 0)
    snprintf(buf, n, " (pid %ld%s%s)", pid, host[0] ? " on " : "", host);
}

fmb_study_lock *fmb_study_lock_take(const fmb_study *st, const char *dir, fmb_error *err) {
  char path[FMB_PATH_MAX];
  if (judge_dir(st, dir, err) != FMB_OK)
    return NULL;
  if (!fmbi_study_path(path, sizeof path, dir, ".lock", NULL)) {
    fmb_errorf(err, FMB_ERR_INPUT, dir, 0, NULL, "the path is too long");
    return NULL;
  }
  int fd = open(path, O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0666);
  struct stat sb;
  if (fd < 0 || fstat(fd, &sb) != 0) {
    fmbi_errorf_errno(err, errno, path, NULL, "cannot open the sweep's lock");
    if (fd >= 0)
      close(fd);
    return NULL;
  }
  if (!S_ISREG(sb.st_mode)) {
    close(fd);
    fmb_errorf(err, FMB_ERR_INPUT, path, 0, NULL,
               "the sweep's lock is %s, not a regular file: remove it",
               fmbi_path_kind(path) ? fmbi_path_kind(path) : "gone");
    return NULL;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int e = errno;
    char who[200];
    holder(fd, who, sizeof who);
    close(fd);
    if (e == EWOULDBLOCK)
      fmb_errorf(err, FMB_ERR_INPUT, path, 0, NULL,
                 "another sweep%s holds this directory's lock: wait for it to end (then "
                 "--resume continues it), or choose another directory",
                 who);
    else
      fmbi_errorf_errno(err, e, path, NULL, "cannot lock the sweep's directory");
    return NULL;
  }
  char host[64] = "", text[128];
  gethostname(host, sizeof host - 1);
  int len = snprintf(text, sizeof text, "%ld %s\n", (long)getpid(), host[0] ? host : "-");
  if (ftruncate(fd, 0) != 0 || pwrite(fd, text, (size_t)len, 0) != len) {
    fmbi_errorf_errno(err, errno, path, NULL, "cannot write the sweep's lock");
    close(fd);
    return NULL;
  }
  fmb_study_lock *l = malloc(sizeof *l);
  if (!l) {
    close(fd);
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
    return NULL;
  }
  l->fd = fd;
  return l;
}

void fmb_study_lock_release(fmb_study_lock *l) {
  if (!l)
    return;
  close(l->fd); /* the last descriptor of the lock's open file: released */
  free(l);
}

void fmbi_study_lock_close_inherited(const fmb_study_lock *l) {
  if (l)
    close(l->fd);
}
