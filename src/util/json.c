/* Writing JSON: the one string escaper and the number formats (util/json.h). */
#include <math.h>

#include "util/json.h"

void fmb_json_write_string(FILE *fp, const char *s) {
  fputc('"', fp);
  for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
    if (*p == '"' || *p == '\\')
      fprintf(fp, "\\%c", *p);
    else if (*p < 0x20)
      fprintf(fp, "\\u%04x", *p);
    else
      fputc(*p, fp);
  }
  fputc('"', fp);
}

void fmbi_json_write_number(FILE *fp, double v) {
  if (isfinite(v))
    fprintf(fp, "%.10g", v);
  else
    fprintf(fp, "null");
}

void fmbi_json_write_exact(FILE *fp, double v) {
  if (isfinite(v))
    fprintf(fp, "%.17g", v);
  else
    fprintf(fp, "null");
}

void fmbi_json_str(FILE *fp, const char *key, const char *value) {
  fprintf(fp, "  \"%s\": ", key);
  fmb_json_write_string(fp, value);
  fprintf(fp, ",\n");
}

void fmbi_json_num(FILE *fp, const char *key, double value) {
  fprintf(fp, "  \"%s\": ", key);
  fmbi_json_write_number(fp, value);
  fprintf(fp, ",\n");
}

void fmbi_json_int(FILE *fp, const char *key, long value) {
  fprintf(fp, "  \"%s\": %ld,\n", key, value);
}

void fmbi_json_bool(FILE *fp, const char *key, int value) {
  fprintf(fp, "  \"%s\": %s,\n", key, value ? "true" : "false");
}

void fmbi_json_vec(FILE *fp, const char *key, const double *v, int n) {
  fprintf(fp, "  \"%s\": [", key);
  for (int i = 0; i < n; i++) {
    if (i)
      fprintf(fp, ", ");
    fmbi_json_write_number(fp, v[i]);
  }
  fprintf(fp, "],\n");
}

void fmbi_json_vec_exact(FILE *fp, const char *key, const double *v, int n) {
  fprintf(fp, "  \"%s\": [", key);
  for (int i = 0; i < n; i++) {
    if (i)
      fprintf(fp, ", ");
    fmbi_json_write_exact(fp, v[i]);
  }
  fprintf(fp, "],\n");
}
