/* Filling error records (internal): one helper for every layer; fmb_errorf and
 * fmb_error_append are public (flexmb/error.h). */
#ifndef FLEXMB_UTIL_ERRORS_H
#define FLEXMB_UTIL_ERRORS_H

#include <stddef.h>

#include "flexmb/error.h"

/* Copy src (NULL: "") into dst of n bytes, truncated to fit. */
void fmbi_copy_bounded(char *dst, size_t n, const char *src);

/* An I/O failure (FMB_ERR_IO) with the operating system's errno e: the message from fmt,
 * then ": " and strerror(e); err->errnum = e. Returns FMB_ERR_IO. */
fmb_status fmbi_errorf_errno(fmb_error *err, int e, const char *file, const char *where,
                             const char *fmt, ...) FMB_PRINTF(5, 6);

/* The same for a numerical failure at simulation time t. */
fmb_status fmbi_errorf_at(fmb_error *err, fmb_status st, double t, const char *where,
                          const char *fmt, ...) FMB_PRINTF(5, 6);

#endif
