/*
 * Files flexmb reads and writes, for a driver (the CLI, a binding, a user's program) that
 * reads or writes beside the library the way it does (docs/reliability.md, "Input files" and
 * "Output files").
 *
 * Input: a regular file of bounded size, opened so that nothing blocks or grows without bound
 * (a FIFO, a device or a socket is refused before it is read; a directory is an I/O error with
 * errno's text; a file over the limit of its kind is refused with its size). FMB_ERR_IO when
 * the operating system refuses (err->errnum set), FMB_ERR_INPUT for a file that is not a
 * regular one or is too large, FMB_ERR_NOMEM; the record is located at the path.
 *
 * Output: a target is written only when it is a regular file or nothing (never a device, a
 * FIFO, a socket, a directory, nor through a symbolic link), never when it is one of the
 * command's inputs or another of its outputs, and always beside itself first (a temporary name
 * in the same folder), renamed into place when complete. A wrong target is bad input
 * (FMB_ERR_INPUT); an operating-system failure is FMB_ERR_IO with errno's text.
 */
#ifndef FLEXMB_FILEIO_H
#define FLEXMB_FILEIO_H

#include <stdint.h>
#include <stdio.h>

#include "flexmb/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------
 * Input files
 * ---------------------------------------------------------------------------------------- */

/* The size limits of each kind of input (bytes): YAML (model, scenario, modal, structure,
 * study), a scenario's input table (CSV), a run's CSV read back (compare, eval, restart), and
 * Gmsh's inputs (.geo and what it includes, .msh, .step). */
#define FMB_INPUT_MAX_YAML ((uint64_t)256 << 20)
#define FMB_INPUT_MAX_TABLE ((uint64_t)256 << 20)
#define FMB_INPUT_MAX_TRACE ((uint64_t)4 << 30)
#define FMB_INPUT_MAX_MESH ((uint64_t)512 << 20)

/* Open path ("rb") as an input of at most max_bytes, named in messages as what says ("the
 * states file"; NULL: "cannot open file: ..."), or NULL with err filled. */
FMB_API FILE *fmb_input_fopen(const char *path, uint64_t max_bytes, const char *what,
                              fmb_error *err);

/* ------------------------------------------------------------------------------------------
 * Output files
 * ---------------------------------------------------------------------------------------- */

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
FMB_API fmb_file_list *fmb_file_list_new(void);
FMB_API void fmb_file_list_free(fmb_file_list *l);
/* Add path (NULL or "" skipped, a path already listed skipped); l NULL: nothing. 0, or -1
 * when out of memory. */
FMB_API int fmb_file_list_add(fmb_file_list *l, const char *path, const char *what);
/* Add every entry of from (NULL: none) to l. 0, or -1 when out of memory. */
FMB_API int fmb_file_list_extend(fmb_file_list *l, const fmb_file_list *from);

/* Judge the target path of an output given by option ("-o", "--summary-json", "--vtk"; NULL:
 * none): refused (FMB_ERR_INPUT, located) when it exists and is not a regular file (lstat: a
 * symbolic link is refused too), when it is one of inputs, or one of outputs (the other files
 * the same command writes; an entry that is path itself by name is skipped). Either list may
 * be NULL. */
FMB_API fmb_status fmb_output_check(const char *path, const char *option,
                                    const fmb_file_list *inputs, const fmb_file_list *outputs,
                                    fmb_error *err);

/* The n outputs of one command (paths[k] given by options[k]; a NULL path skipped) are n
 * files: refused (FMB_ERR_INPUT) when two name the same file (by name, or device and inode). */
FMB_API fmb_status fmb_output_distinct(const char *const *paths, const char *const *options, int n,
                                       fmb_error *err);

/* One output being written: fp writes tmp, renamed onto path by fmb_output_commit. */
typedef struct fmb_output {
  FILE *fp;
  char path[FMB_PATH_MAX];
  char tmp[FMB_PATH_MAX + 40];
  const char *option;
  int tmp_ours; /* tmp is a name of the library's (removed on failure) */
} fmb_output;

/* Open a file beside path for writing: tmp names it (a run's "PATH.partial", which must be a
 * regular file or nothing), NULL: a new temporary name in path's folder. Opened with
 * O_CREAT|O_NOFOLLOW|O_NONBLOCK (a FIFO never blocks), checked to be a regular file, locked
 * against a second process writing the same file (refused, FMB_ERR_INPUT). Does not judge
 * path itself: call fmb_output_check first. */
FMB_API fmb_status fmb_output_open(fmb_output *o, const char *path, const char *tmp,
                                   const char *option, fmb_error *err);
/* fmb_output_check(path, option, NULL, NULL) and, when path may be written,
 * fmb_output_open(o, path, NULL, option): a file whose inputs were judged by the caller. */
FMB_API fmb_status fmb_output_create(fmb_output *o, const char *path, const char *option,
                                     fmb_error *err);
/* Close, then rename tmp onto path, after checking again (lstat) that path is a regular file
 * or nothing: FMB_ERR_IO with errno's text when the writes failed (a full disk). On failure
 * tmp is removed unless it was named by the caller. */
FMB_API fmb_status fmb_output_commit(fmb_output *o, fmb_error *err);
/* Close and remove tmp (only while it is a regular file). */
FMB_API void fmb_output_discard(fmb_output *o);

#ifdef __cplusplus
}
#endif
#endif /* FLEXMB_FILEIO_H */
