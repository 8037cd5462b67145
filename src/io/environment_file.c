/* The `environment:` section of a scenario file (docs/file_formats.md, docs/gnc.md): the
 * physical surroundings of the system. `orbit: {mean_motion: n}` makes B0 the non-rotating
 * frame that falls with a circular reference orbit of mean motion n (the engine's tidal field,
 * src/engine/orbit.c); it lands in the run's options (fmb_options.orbit_mean_motion), so every
 * driver that evaluates the scenario's model feels it. */
#include "io/environment_file.h"

typedef struct orbit_in {
  double mean_motion;
} orbit_in;

static const fmbi_field environment_fields[] = {
    FMB_SECTION("orbit", "{mean_motion}: a circular reference orbit, B0 falling with it"),
    FMB_FIELDS_END};
static const fmbi_field orbit_fields[] = {
    FMB_NUMBER(orbit_in, "mean_motion", mean_motion,
               FMB_FIELD_REQUIRED | FMB_FIELD_POSITIVE | FMB_FIELD_FINITE | FMB_FIELD_SIGN_FIRST,
               1.0, "rad/s", "n of the circular reference orbit (2 pi / period)"),
    FMB_FIELDS_END};

const fmbi_field *const *fmbi_environment_tables(void) {
  static const fmbi_field *const tables[] = {environment_fields, orbit_fields, NULL};
  return tables;
}

fmb_status fmbi_environment_read(const fmbi_yaml *y, struct fy_node *map, int line,
                                 fmb_options *opt) {
  fmb_status st;
  struct fy_node *n;
  int oline;
  orbit_in in = {0};
  if ((st = fmbi_yaml_map(y, map, line, "environment", "environment")) ||
      (st = fmbi_fields_check_keys(y, map, line, "environment", environment_fields)))
    return st;
  if (!(n = fmbi_yaml_get(map, "orbit", &oline)))
    return FMB_OK;
  if ((st = fmbi_yaml_map(y, n, oline, "environment.orbit", "orbit")) ||
      (st = fmbi_fields_read(y, n, oline, "environment.orbit", orbit_fields, &in)))
    return st;
  opt->orbit_mean_motion = in.mean_motion;
  return FMB_OK;
}
