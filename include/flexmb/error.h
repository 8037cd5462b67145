/*
 * flexmb status codes and the error record every function fills (file, line, where, time,
 * message). Included by every other flexmb header.
 */
#ifndef FLEXMB_ERROR_H
#define FLEXMB_ERROR_H

#include <stddef.h>

#include "flexmb/export.h" /* FMB_API */

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------
 * Status and error record
 * ---------------------------------------------------------------------------------------- */

typedef enum fmb_status {
  FMB_OK = 0,
  FMB_ERR_INPUT = 2,      /* bad or missing model, scenario, modal file, or a bad argument */
  FMB_ERR_NUMERIC = 3,    /* non-finite state, singular Z, Euler singularity, no convergence */
  FMB_ERR_IO = 4,         /* cannot write an output file */
  FMB_ERR_NOMEM = 5,      /* allocation failed */
  FMB_ERR_INTERRUPTED = 6 /* the caller asked the run to stop (fmb_run_options.stop) */
} fmb_status;

#define FMB_NAME_MAX 48
#define FMB_PATH_MAX 512

typedef struct fmb_error {
  fmb_status status;
  char file[FMB_PATH_MAX];      /* file the problem is in, "" if none */
  int line;                     /* 1-based line in that file, 0 if none */
  char where[FMB_NAME_MAX * 2]; /* body, hinge, coordinate or field name, "" if none */
  double time;                  /* simulation time of a numerical failure, NaN otherwise */
  char msg[1024];               /* what went wrong and what was expected */
  int errnum; /* the operating system's errno of an I/O failure (FMB_ERR_IO), 0 if none */
  int signum; /* the signal that stopped a run (FMB_ERR_INTERRUPTED), 0 if none */
} fmb_error;

/* Clear an error record (status FMB_OK, time NaN). */
FMB_API void fmb_error_clear(fmb_error *err);
/* One-line human-readable form: "file:line: where: msg" (parts omitted when empty). */
FMB_API const char *fmb_error_format(const fmb_error *err, char *buf, size_t bufsz);
/* Name of a status code. */
FMB_API const char *fmb_status_name(fmb_status s);
/* Seconds since an arbitrary origin on a monotonic clock (the reports' wall_s, benchmarks). */
FMB_API double fmb_now_s(void);
/* The rule for a file that cannot be read (docs/reliability.md, "Exit codes"), applied by the
 * CLI and both bindings before they report err: a bad input (FMB_ERR_INPUT) caused by a file
 * that cannot be opened and read (absent, a directory, not allowed, ...) is the I/O error it
 * is: status FMB_ERR_IO, errnum set, errno's text in the message. Such a record gives errno's
 * text after a colon already ("cannot open file: No such file or directory"), or quotes the
 * path after "cannot open" or "cannot read" ("cannot open the mesh source 'plate.geo'": a
 * path that cannot be read now, as written and relative to the record's file's folder). A
 * record of bad input or I/O with errnum set is FMB_ERR_IO with errno's text. Returns err->status.
 */
FMB_API fmb_status fmb_error_classify(fmb_error *err);

/* ------------------------------------------------------------------------------------------
 * Filling a record and wording a message (for a driver's own errors, as the library does)
 * ---------------------------------------------------------------------------------------- */

#if defined(__GNUC__) || defined(__clang__)
#define FMB_PRINTF(fmt_index, first_arg) __attribute__((format(printf, fmt_index, first_arg)))
#else
#define FMB_PRINTF(fmt_index, first_arg)
#endif

/* Clear err (may be NULL) and fill it: status st, file (NULL: none), line (0: none), where
 * (NULL: none) and the message from fmt; time NaN. Returns st. */
FMB_API fmb_status fmb_errorf(fmb_error *err, fmb_status st, const char *file, int line,
                              const char *where, const char *fmt, ...) FMB_PRINTF(6, 7);
/* Append to err->msg (truncated to fit), keeping the rest of the record. */
FMB_API void fmb_error_append(fmb_error *err, const char *fmt, ...) FMB_PRINTF(2, 3);

/* "Did you mean": the candidate closest to a misspelt name if it is close enough to be a
 * likely misspelling (edit distance at most 1 for names of up to 4 characters, 2 up to 8, 3
 * beyond), else NULL. next(i, user) returns candidate i, NULL past the last one. */
FMB_API const char *fmb_suggest(const char *name, const char *(*next)(int i, void *user),
                                void *user);
/* The same over a NULL-terminated array of names. */
FMB_API const char *fmb_suggest_list(const char *name, const char *const *names);

#ifdef __cplusplus
}
#endif
#endif /* FLEXMB_ERROR_H */
