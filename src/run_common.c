/* Internal helpers shared by the run drivers and the CSV readers (see run_common.h). */
#include "run_common.h"
#include "flexmb/run.h"

#include <ctype.h>
#include <string.h>
#include <time.h>

double fmb_now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void fmb_copy_bounded(char *dst, size_t n, const char *src) {
  size_t k = strlen(src ? src : "");
  if (k >= n)
    k = n - 1;
  memcpy(dst, src ? src : "", k);
  dst[k] = '\0';
}

fmb_status fmb_error_set(fmb_error *err, fmb_status st, const char *file, const char *where,
                         const char *msg) {
  fmb_error_clear(err);
  err->status = st;
  fmb_copy_bounded(err->file, sizeof err->file, file);
  fmb_copy_bounded(err->where, sizeof err->where, where);
  fmb_copy_bounded(err->msg, sizeof err->msg, msg);
  return st;
}

double fmb_column_value(const fmb_model *m, const fmb_data *d, const fmb_outputs *o, int kind,
                        int idx) {
  const double *s = fmb_data_state_const(d);
  switch (kind) {
  case FMB_COL_T:
    return fmb_data_time(d);
  case FMB_COL_Y:
    return s[idx];
  case FMB_COL_YD:
    return s[fmb_model_ny(m) + idx];
  case FMB_COL_P:
    return o->momentum[idx];
  case FMB_COL_L:
    return o->angmom[idx];
  case FMB_COL_EK:
    return o->energy_kinetic;
  case FMB_COL_EE:
    return o->energy_elastic;
  case FMB_COL_ET:
    return o->energy_kinetic + o->energy_elastic;
  case FMB_COL_WI:
    return o->work_input;
  case FMB_COL_WD:
    return o->work_damping;
  case FMB_COL_EEP:
    return idx < 3 ? o->ee_pos[idx] : o->ee_euler[idx - 3];
  case FMB_COL_TIP:
    return fmb_data_tip_deflection(m, d, idx);
  default:
    return 0;
  }
}

int fmb_column_parse_vector(const char *name, int *kind, int *idx) {
  static const char *const pose[6] = {"x", "y", "z", "alpha", "beta", "gamma"};
  static const struct {
    const char *prefix;
    int kind, n;
  } vec[] = {{"momentum_", FMB_COL_P, 3}, {"angmom_", FMB_COL_L, 3}, {"ee_", FMB_COL_EEP, 6}};
  for (size_t v = 0; v < sizeof vec / sizeof vec[0]; v++) {
    size_t len = strlen(vec[v].prefix);
    if (strncmp(name, vec[v].prefix, len))
      continue;
    for (int k = 0; k < vec[v].n; k++)
      if (!strcmp(name + len, pose[k]))
        return *kind = vec[v].kind, *idx = k, 1;
  }
  return 0;
}

void fmb_tip_column_name(const fmb_model *m, int b, char *buf, size_t n) {
  const char *nm = fmb_model_body_name(m, b);
  const char *dg = (nm[0] == 'B' && nm[1] >= '0' && nm[1] <= '9') ? nm + 1 : nm;
  snprintf(buf, n, "tip%.*s_y", FMB_NAME_MAX - 8, dg);
}

void fmb_csv_write_header(FILE *fp, const char (*names)[FMB_NAME_MAX], int n) {
  for (int k = 0; k < n; k++)
    fprintf(fp, k ? ",%s" : "%s", names[k]);
  fputc('\n', fp);
}

char *fmb_csv_trim(char *s) {
  while (isspace((unsigned char)*s))
    s++;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1]))
    s[--n] = '\0';
  if (n >= 2 && s[0] == '"' && s[n - 1] == '"') {
    s[n - 1] = '\0';
    s++;
  }
  return s;
}

fmb_options fmb_run_path(const fmb_options *scenario, const fmb_run_options *ro) {
  fmb_options o = *scenario;
  if (ro && ro->solver_set) {
    o.solver = ro->solver;
    if (!ro->assembly_set && o.assembly == FMB_ASSEMBLY_ARTICULATED)
      o.assembly = FMB_ASSEMBLY_COMPOSITE;
  }
  if (ro && ro->assembly_set)
    o.assembly = ro->assembly;
  return o;
}
