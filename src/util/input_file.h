/* Input files read by flexmb itself or handed to a library (Gmsh): a regular file of bounded
 * size, opened so that nothing can block or grow without bound (docs/reliability.md, "Input
 * files"). A FIFO, a device or a socket is refused before it is read (it is opened with
 * O_NONBLOCK, so a FIFO without a writer never blocks the open); a directory is an I/O error
 * with errno's text (EISDIR); a file larger than the limit of its kind is refused with its
 * size.
 *
 * Messages name the file as `what` says ("the mesh source 'x.geo'"); what NULL: the reader's
 * own file, located at path, as "cannot open file: ..." and "cannot read it: ...". Status:
 * FMB_ERR_IO (exit 4) when the operating system refuses (missing, no permission, a directory,
 * a read error; err->errnum set), FMB_ERR_INPUT (exit 2) for a file that is not a regular one
 * or is too large, FMB_ERR_NOMEM. Errors are located at path (err->file; line 0); a caller
 * that names the file from another one relocates the record. The size limits and
 * fmb_input_fopen are public (flexmb/fileio.h). */
#ifndef FLEXMB_UTIL_INPUT_FILE_H
#define FLEXMB_UTIL_INPUT_FILE_H

#include <stdint.h>
#include <stdio.h>

#include "flexmb/fileio.h" /* the size limits, fmb_input_fopen */

/* Open path for reading: a file descriptor (blocking reads), or -1 with err filled. */
int fmbi_input_open(const char *path, uint64_t max_bytes, const char *what, fmb_error *err);

/* Check path as fmbi_input_open does and close it again: for a file another library opens. */
fmb_status fmbi_input_check(const char *path, uint64_t max_bytes, const char *what, fmb_error *err);

/* The whole file into *text (malloc'd, NUL-terminated, *len bytes): at most max_bytes even if
 * the file grows while it is read. *text NULL and *len 0 on failure. */
fmb_status fmbi_input_read(const char *path, uint64_t max_bytes, const char *what, char **text,
                           size_t *len, fmb_error *err);

/* Locate err (filled by one of the above) where the file is named: file, line, where
 * (NULL: none), keeping its status, message and errno. Returns err->status. */
fmb_status fmbi_input_locate(fmb_error *err, const char *file, int line, const char *where);

#endif
