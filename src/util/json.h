/* Writing JSON (internal): the one string escaper and number formats every layer's summary
 * uses, and the summary keys written one per line, "  \"key\": value,\n". */
#ifndef FLEXMB_UTIL_JSON_H
#define FLEXMB_UTIL_JSON_H

#include <stdio.h>

#include "flexmb/error.h" /* FMB_API */

/* A JSON string literal (quotes, backslashes and control characters escaped; NULL as "";
 * public in flexmb/run.h). */
FMB_API void fmb_json_write_string(FILE *fp, const char *s);
/* A number with 10 significant digits, null when not finite. */
void fmbi_json_write_number(FILE *fp, double v);
/* A number to the last bit (17 significant digits), null when not finite. */
void fmbi_json_write_exact(FILE *fp, double v);

void fmbi_json_str(FILE *fp, const char *key, const char *value);
void fmbi_json_num(FILE *fp, const char *key, double value);
void fmbi_json_int(FILE *fp, const char *key, long value);
void fmbi_json_bool(FILE *fp, const char *key, int value);
/* "key": [v0, v1, ...] (10 digits) */
void fmbi_json_vec(FILE *fp, const char *key, const double *v, int n);
/* "key": [v0, v1, ...] to the last bit */
void fmbi_json_vec_exact(FILE *fp, const char *key, const double *v, int n);

#endif
