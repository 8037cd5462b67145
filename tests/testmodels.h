/* Shared test helpers: loading shipped models and deterministic random states. */
#ifndef FLEXMB_TESTMODELS_H
#define FLEXMB_TESTMODELS_H
#include <stdio.h>
#include <stdlib.h>

#include "flexmb/files.h"

static inline fmb_model *tm_load(const char *rel) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", FLEXMB_SOURCE_DIR, rel);
  fmb_error err;
  fmb_model *m = fmb_model_load(path, &err);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "load %s: %s\n", rel, fmb_error_format(&err, buf, sizeof buf));
  }
  return m;
}

static inline fmb_scenario *tm_scenario(const char *rel) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", FLEXMB_SOURCE_DIR, rel);
  fmb_error err;
  fmb_scenario *s = fmb_scenario_load(path, &err);
  if (!s) {
    char buf[2048];
    fprintf(stderr, "load %s: %s\n", rel, fmb_error_format(&err, buf, sizeof buf));
  }
  return s;
}

static unsigned long long tm_rng = 88172645463325252ull;
static inline double tm_rand(void) { /* uniform in [-1, 1) */
  tm_rng ^= tm_rng << 13;
  tm_rng ^= tm_rng >> 7;
  tm_rng ^= tm_rng << 17;
  return (double)(tm_rng >> 11) / 4503599627370496.0 - 1.0;
}

/* random state: angles in [-1, 1], Euler beta kept away from the singularity */
static inline void tm_random_state(const fmb_model *m, double *state, double qs, double vs) {
  int ny = fmb_model_ny(m);
  for (int i = 0; i < fmb_model_nstate(m); i++)
    state[i] = 0;
  for (int i = 0; i < ny; i++) {
    state[i] = qs * tm_rand();
    state[ny + i] = vs * tm_rand();
  }
}
#endif
