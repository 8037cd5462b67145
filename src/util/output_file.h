/* Output files (internal): every file flexmb writes goes through here. A target is written
 * only when it is a regular file or nothing (never a device, a FIFO, a socket, a directory,
 * nor through a symbolic link), never when it is one of the command's inputs or another of its
 * outputs, and always beside itself first (a temporary name in the same folder, or the run's
 * ".partial"), renamed into place when complete. A wrong target is bad input (FMB_ERR_INPUT);
 * an operating-system failure is FMB_ERR_IO with errno's text. */
#ifndef FLEXMB_UTIL_OUTPUT_FILE_H
#define FLEXMB_UTIL_OUTPUT_FILE_H

#include <stdio.h>

#include "flexmb/error.h"

/* The files a command read (or will write): each path with what it is, a phrase such as
 * "the URDF" or "an input table" (a string that outlives the list). */
typedef struct fmb_file_entry {
  char path[FMB_PATH_MAX];
  const char *what;
} fmb_file_entry;

typedef struct fmb_file_list {
  int n, cap;
  fmb_file_entry *e;
} fmb_file_list;

/* A new empty list (NULL: out of memory); fmb_file_list_free(NULL) does nothing. */
fmb_file_list *fmb_file_list_new(void);
void fmb_file_list_free(fmb_file_list *l);
/* Add path (NULL or "" skipped, a path already listed skipped); l NULL: nothing. 0, or -1
 * when out of memory. */
int fmb_file_list_add(fmb_file_list *l, const char *path, const char *what);
/* Add every entry of from (NULL: none) to l. 0, or -1 when out of memory. */
int fmb_file_list_extend(fmb_file_list *l, const fmb_file_list *from);
/* The entry of l that is the same file as path (same device and inode when both exist, else
 * the same resolved name), NULL if none. */
const fmb_file_entry *fmb_file_list_find(const fmb_file_list *l, const char *path);

/* 1 if the paths a and b name the same file (as fmb_file_list_find). */
int fmb_same_file(const char *a, const char *b);

/* Judge the target path of an output given by option ("-o", "--summary-json", "--vtk"; NULL:
 * none): refused (FMB_ERR_INPUT, located) when it exists and is not a regular file (lstat: a
 * symbolic link is refused too), when it is one of inputs, or one of outputs (the other files
 * the same command writes; an entry that is path itself by name is skipped). Either list may
 * be NULL. */
fmb_status fmb_output_check(const char *path, const char *option, const fmb_file_list *inputs,
                            const fmb_file_list *outputs, fmb_error *err);

/* The n outputs of one command (paths[k] given by options[k]; a NULL path skipped) are n
 * files: refused (FMB_ERR_INPUT) when two name the same file (by name, or device and inode). */
fmb_status fmb_output_distinct(const char *const *paths, const char *const *options, int n,
                               fmb_error *err);

/* Judge an output folder: refused when it exists and is not a directory, or is a symbolic
 * link; create 1: made when absent (its parents too), FMB_ERR_IO with errno's text on failure. */
fmb_status fmb_output_dir(const char *dir, const char *option, int create, fmb_error *err);

/* One output being written: fp writes tmp, renamed onto path by fmb_output_commit. */
typedef struct fmb_output {
  FILE *fp;
  char path[FMB_PATH_MAX];
  char tmp[FMB_PATH_MAX + 40];
  const char *option;
  int tmp_ours; /* tmp is a name of this module's (removed on failure) */
} fmb_output;

/* Open a file beside path for writing: tmp names it (the run's "PATH.partial", which must be
 * a regular file or nothing), NULL: a new temporary name in path's folder. Opened with
 * O_CREAT|O_NOFOLLOW|O_NONBLOCK (a FIFO never blocks), checked to be a regular file, locked
 * against a second process writing the same file (refused, FMB_ERR_INPUT). Does not
 * judge path itself: call fmb_output_check first. */
fmb_status fmb_output_open(fmb_output *o, const char *path, const char *tmp, const char *option,
                           fmb_error *err);
/* Close the file (o->fp NULL afterwards), keeping tmp: FMB_ERR_IO with errno's text when the
 * writes failed (a full disk). Closing twice does nothing. */
fmb_status fmb_output_close(fmb_output *o, fmb_error *err);
/* Close, then rename tmp onto path, after checking again (lstat) that path is a regular file
 * or nothing. On failure tmp is removed unless it was named by the caller. */
fmb_status fmb_output_commit(fmb_output *o, fmb_error *err);
/* Close and remove tmp (only while it is a regular file). */
void fmb_output_discard(fmb_output *o);

/* How fmb_output_open_fd opens: emptied, a new file (O_EXCL), or its content kept (to append). */
enum { FMB_OUTPUT_EMPTY, FMB_OUTPUT_NEW, FMB_OUTPUT_KEEP };

/* The file descriptor of fmb_output_open for a writer without stdio, locked (flock, released
 * when it is closed): >= 0, or -1 with errno (the open failed), -2 when name is not a regular
 * file, -3 when another process holds its lock. */
int fmb_output_open_fd(const char *name, int mode);
/* Rename tmp onto path after checking (lstat) that path is a regular file or nothing. */
fmb_status fmb_output_rename(const char *tmp, const char *path, const char *option, fmb_error *err);

/* Remove path when it is a regular file (an earlier result), never anything else (lstat).
 * 1 removed, 0 not. */
int fmb_output_remove_stale(const char *path);

/* What the file at path is, for messages ("a character device", "a FIFO", "a directory",
 * "a symbolic link", ...; lstat), "" when it is a regular file, NULL when it does not exist. */
const char *fmb_file_kind(const char *path);

#endif
