/* Filling error records (internal): one helper for every layer. */
#ifndef FLEXMB_UTIL_ERRORS_H
#define FLEXMB_UTIL_ERRORS_H

#include <stddef.h>

#include "flexmb/error.h"

#if defined(__GNUC__) || defined(__clang__)
#define FMB_PRINTF(fmt_index, first_arg) __attribute__((format(printf, fmt_index, first_arg)))
#else
#define FMB_PRINTF(fmt_index, first_arg)
#endif

/* Copy src (NULL: "") into dst of n bytes, truncated to fit. */
void fmb_copy_bounded(char *dst, size_t n, const char *src);

/* Clear err (may be NULL) and fill it: status st, file (NULL: none), line (0: none), where
 * (NULL: none) and the message from fmt; time NaN. Returns st. */
fmb_status fmb_errorf(fmb_error *err, fmb_status st, const char *file, int line, const char *where,
                      const char *fmt, ...) FMB_PRINTF(6, 7);

/* An I/O failure (FMB_ERR_IO) with the operating system's errno e: the message from fmt,
 * then ": " and strerror(e); err->errnum = e. Returns FMB_ERR_IO. */
fmb_status fmb_errorf_errno(fmb_error *err, int e, const char *file, const char *where,
                            const char *fmt, ...) FMB_PRINTF(5, 6);

/* The same for a numerical failure at simulation time t. */
fmb_status fmb_errorf_at(fmb_error *err, fmb_status st, double t, const char *where,
                         const char *fmt, ...) FMB_PRINTF(5, 6);

/* Append to err->msg (truncated to fit), keeping the rest of the record. */
void fmb_error_append(fmb_error *err, const char *fmt, ...) FMB_PRINTF(2, 3);

#endif
