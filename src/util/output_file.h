/* Output files (internal; the part a driver uses is public: flexmb/fileio.h): every file
 * flexmb writes goes through here. A target is written only when it is a regular file or
 * nothing (never a device, a FIFO, a socket, a directory, nor through a symbolic link), never
 * when it is one of the command's inputs or another of its outputs, and always beside itself
 * first (a temporary name in the same folder, or the run's ".partial"), renamed into place when
 * complete. A wrong target is bad input (FMB_ERR_INPUT); an operating-system failure is
 * FMB_ERR_IO with errno's text. */
#ifndef FLEXMB_UTIL_OUTPUT_FILE_H
#define FLEXMB_UTIL_OUTPUT_FILE_H

#include <stdio.h>

#include "flexmb/fileio.h" /* the file list, fmb_output_check, _open, _commit, _discard */

/* The entry of l that is the same file as path (same device and inode when both exist, else
 * the same resolved name), NULL if none. */
const fmb_file_entry *fmbi_file_list_find(const fmb_file_list *l, const char *path);

/* 1 if the paths a and b name the same file (as fmbi_file_list_find). */
int fmbi_same_file(const char *a, const char *b);

/* Judge an output folder: refused when it exists and is not a directory, or is a symbolic
 * link; create 1: made when absent (its parents too), FMB_ERR_IO with errno's text on failure. */
fmb_status fmbi_output_dir(const char *dir, const char *option, int create, fmb_error *err);

/* Close the file (o->fp NULL afterwards), keeping tmp: FMB_ERR_IO with errno's text when the
 * writes failed (a full disk). Closing twice does nothing. */
fmb_status fmbi_output_close(fmb_output *o, fmb_error *err);

/* How fmbi_output_open_fd opens: emptied, a new file (O_EXCL), or its content kept (to append). */
enum { FMB_OUTPUT_EMPTY, FMB_OUTPUT_NEW, FMB_OUTPUT_KEEP };

/* The file descriptor of fmb_output_open for a writer without stdio, locked (flock, released
 * when it is closed): >= 0, or -1 with errno (the open failed), -2 when name is not a regular
 * file, -3 when another process holds its lock. */
int fmbi_output_open_fd(const char *name, int mode);
/* Rename tmp onto path after checking (lstat) that path is a regular file or nothing. */
fmb_status fmbi_output_rename(const char *tmp, const char *path, const char *option,
                              fmb_error *err);

/* Remove path when it is a regular file (an earlier result), never anything else (lstat).
 * 1 removed, 0 not. */
int fmbi_output_remove_stale(const char *path);

/* What the file at path is, for messages ("a character device", "a FIFO", "a directory",
 * "a symbolic link", ...; lstat), "" when it is a regular file, NULL when it does not exist. */
const char *fmbi_path_kind(const char *path);

#endif
