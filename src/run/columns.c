/* The output columns every run writes (see columns.h). */
#include "run/columns.h"
#include "flexmb/run.h"

#include <string.h>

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
