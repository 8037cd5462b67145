/* The summary JSON of a run: the keys only the run's layer has (the rest is util/json.c). */
#include "run/summary_json.h"

void fmbi_json_named(FILE *fp, const char *key, int n, const char (*names)[FMB_NAME_MAX],
                     const double *v) {
  fprintf(fp, "  \"%s\": {", key);
  for (int i = 0; i < n; i++) {
    fprintf(fp, "%s", i ? ", " : "");
    fmb_json_write_string(fp, names[i]);
    fprintf(fp, ": ");
    fmbi_json_write_number(fp, v[i]);
  }
  fprintf(fp, "},\n");
}
