/* Helpers shared by the FE modal tests (tests/fe/test_fe_*.c). */
#ifndef FLEXMB_FE_TEST_H
#define FLEXMB_FE_TEST_H
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexmb/fe.h"
#include "testutil.h"

static const double fe_test_pi = 3.14159265358979323846;

/* Solve a plate; on failure print the error and return NULL. */
static inline fmb_fe_modes *fe_test_solve(double L, double w, double c, double rho, double E,
                                          double nu, int nx, int nz, fmb_fe_bc bc, double seg,
                                          int n_modes) {
  fmb_fe_plate p;
  fmb_fe_plate_default(&p);
  p.length = L, p.width = w, p.thickness = c, p.density = rho, p.youngs = E, p.poisson = nu;
  p.nx = nx, p.nz = nz, p.bc = bc, p.segment_width = seg;
  fmb_fe_options o;
  fmb_fe_options_default(&o);
  o.n_modes = n_modes;
  fmb_error err;
  memset(&err, 0, sizeof err);
  fmb_fe_modes *r = NULL;
  if (fmb_fe_solve(&p, &o, &r, &err) != FMB_OK) {
    fprintf(stderr, "fmb_fe_solve failed: %s: %s\n", err.where, err.msg);
    return NULL;
  }
  return r;
}

/* Table 2 wings (spec conventions §4). */
static inline fmb_fe_modes *fe_test_wing(int target, int nx, int nz, fmb_fe_bc bc, double seg,
                                         int n_modes) {
  return fe_test_solve(target ? 16.262 : 8.88, target ? 2.29 : 2.33, 0.025, 30.0, 8e9, 0.3, nx, nz,
                       bc, seg, n_modes);
}
#endif
