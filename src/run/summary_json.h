/* Writing the summary JSON of a run (internal): one key per line, "  \"key\": value,\n";
 * the string escaper and the number formats are util/json.h's, shared by every layer. */
#ifndef FLEXMB_RUN_SUMMARY_JSON_H
#define FLEXMB_RUN_SUMMARY_JSON_H

#include <stdio.h>

#include "flexmb/flexmb.h"
#include "util/json.h"

/* "key": {"name0": v0, ...} */
void fmbi_json_named(FILE *fp, const char *key, int n, const char (*names)[FMB_NAME_MAX],
                     const double *v);

#endif
