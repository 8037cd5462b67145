/* Writing the summary JSON of a run (internal): one key per line, "  \"key\": value,\n". */
#ifndef FLEXMB_RUN_SUMMARY_JSON_H
#define FLEXMB_RUN_SUMMARY_JSON_H

#include <stdio.h>

#include "flexmb/flexmb.h"
#include "flexmb/run.h" /* fmb_json_write_string (public) */

/* A JSON string literal (quotes, backslashes and control characters escaped). */
void fmb_json_write_string(FILE *fp, const char *s);
/* A number with 10 significant digits, null when not finite. */
void fmb_json_write_number(FILE *fp, double v);

void fmb_json_str(FILE *fp, const char *key, const char *value);
void fmb_json_num(FILE *fp, const char *key, double value);
void fmb_json_int(FILE *fp, const char *key, long value);
void fmb_json_bool(FILE *fp, const char *key, int value);
/* "key": [v0, v1, ...] */
void fmb_json_vec(FILE *fp, const char *key, const double *v, int n);
/* "key": {"name0": v0, ...} */
void fmb_json_named(FILE *fp, const char *key, int n, const char (*names)[FMB_NAME_MAX],
                    const double *v);

#endif
