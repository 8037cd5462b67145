/* The `prescribed:` section of a scenario file (docs/file_formats.md): coordinates whose
 * motion is imposed, each held (`hold`) or driven by the spin-up profile
 * (`{spinup: {rate: W, ramp_time: T}}`, fmb_signal_spinup), through the prescribed-motion
 * solve of the engine (fmb_data_set_prescribed): the constraint force that realizes it does
 * the input work. */
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "io/scenario_read.h"
#include "util/suggest.h"

/* A spin-up: {spinup: {rate, ramp_time}}. */
typedef struct spinup_in {
  double rate, ramp_time;
} spinup_in;
static const fmbi_field motion_fields[] = {
    FMB_SECTION("spinup", "{rate, ramp_time}: the spin-up of Kane, Ryan and Banerjee"),
    FMB_FIELDS_END};
static const fmbi_field spinup_fields[] = {
    FMB_NUMBER(spinup_in, "rate", rate, FMB_FIELD_REQUIRED, 1e6, "rad/s", "the final rate"),
    FMB_NUMBER(spinup_in, "ramp_time", ramp_time, FMB_FIELD_REQUIRED, 1e9, "s",
               "the time to reach it (> 0)"),
    FMB_FIELDS_END};

const fmbi_field *const *fmbi_prescribed_tables(void) {
  static const fmbi_field *const tables[] = {motion_fields, spinup_fields, NULL};
  return tables;
}

static fmb_status read_spinup(const fmbi_yaml *y, struct fy_node *v, int line, const char *where,
                              fmb_scenario *sc, int iy) {
  struct fy_node *n;
  int sline, rline = 0;
  spinup_in in = {0, 0};
  fmb_status st;
  if ((st = fmbi_yaml_map(y, v, line, where, "a prescribed motion (hold or {spinup: ...})")) ||
      (st = fmbi_fields_check_keys(y, v, line, where, motion_fields)) ||
      (st = fmbi_yaml_require(y, v, line, where, "spinup", &n, &sline)) ||
      (st = fmbi_yaml_map(y, n, sline, where, "spinup")) ||
      (st = fmbi_fields_read(y, n, sline, where, spinup_fields, &in)))
    return st;
  double rate = in.rate, ramp = in.ramp_time;
  fmbi_yaml_get(n, "ramp_time", &rline);
  if (!(ramp > 0))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, rline, where, "ramp_time must be > 0, got %g", ramp);
  if (sc->state0[fmb_model_nq(sc->model) + iy] != 0.0)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, sline, where,
                          "a spin-up starts at rest: the initial rate of %s must be 0",
                          fmb_model_coord_name(sc->model, iy));
  sc->presc_accel[iy] = fmb_signal_spinup(rate, ramp, 2);
  return sc->presc_accel[iy] ? FMB_OK
                             : fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, where, "out of memory");
}

static const char *hinge_name_next(int i, void *user) {
  const fmb_model *m = user;
  return i < fmb_model_nhinge(m) ? fmb_model_hinge_name(m, i) : NULL;
}

static fmb_status read_entry(const fmbi_yaml *y, struct fy_node *k, struct fy_node *v, int kline,
                             fmb_scenario *sc) {
  const fmb_model *m = sc->model;
  char key[FMB_NAME_MAX], where[FMB_NAME_MAX + 16], word[16];
  int vline = fmbi_yaml_line(v, kline);
  fmb_status st = fmbi_yaml_string(y, k, kline, "prescribed", "key", key, sizeof key);
  if (st)
    return st;
  snprintf(where, sizeof where, "prescribed.%s", key);
  int j = fmb_model_find_hinge(m, key);
  if (j < 0) {
    const char *close = fmb_suggest(key, hinge_name_next, (void *)m);
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "prescribed",
                          "'%s' is not a hinge or hinge coordinate of model %s%s%s%s", key,
                          fmb_model_name(m), close ? "; did you mean '" : "", close ? close : "",
                          close ? "'?" : "");
  }
  fmb_hinge_type type = fmb_model_hinge_type(m, j);
  if (type != FMB_HINGE_REVOLUTE && type != FMB_HINGE_PRISMATIC)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "prescribed",
                          "hinge %s is not revolute or prismatic: only a hinge with one "
                          "coordinate is prescribed here",
                          fmb_model_hinge_name(m, j));
  int iy = fmb_model_hinge_yoff(m, j);
  if (sc->prescribed[iy])
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "prescribed", "hinge %s is given twice",
                          fmb_model_hinge_name(m, j));
  if (sc->hinge_input && sc->hinge_input[iy])
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "prescribed",
                          "hinge %s has an input too: a prescribed coordinate takes none",
                          fmb_model_hinge_name(m, j));
  sc->prescribed[iy] = 1;
  sc->n_prescribed++;
  if (fy_node_is_scalar(v)) {
    if ((st = fmbi_yaml_string(y, v, vline, where, "value", word, sizeof word)))
      return st;
    if (strcmp(word, "hold"))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, vline, where,
                            "expected hold or {spinup: {rate: ..., ramp_time: ...}}, got '%s'",
                            word);
    return FMB_OK;
  }
  return read_spinup(y, v, vline, where, sc, iy);
}

fmb_status fmbi_scenario_read_prescribed(const fmbi_yaml *y, struct fy_node *map, int line,
                                         fmb_scenario *sc) {
  int ny = fmb_model_ny(sc->model);
  fmb_status st = fmbi_yaml_map(y, map, line, "", "prescribed");
  if (st)
    return st;
  sc->prescribed = calloc((size_t)(ny > 0 ? ny : 1), 1);
  sc->presc_accel = calloc((size_t)(ny > 0 ? ny : 1), sizeof *sc->presc_accel);
  if (!sc->prescribed || !sc->presc_accel)
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, "prescribed", "out of memory");
  void *it = NULL;
  struct fy_node_pair *p;
  while (!st && (p = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(p);
    st = read_entry(y, k, fy_node_pair_value(p), fmbi_yaml_line(k, line), sc);
  }
  return st;
}
