/* The run driver's former SUNDIALS interface (sundials.h) over the public stepper: an
 * fmb_stepper of a SUNDIALS method with the driver's options, advanced by fmb_advance. */
#include <stdlib.h>

#include "integrate/sundials.h"
#include "util/errors.h"

struct fmb_sun {
  const fmb_model *m;
  fmb_data *d;
  fmb_stepper *s;
};

fmb_sun *fmb_sun_create(fmb_method method, const fmb_model *m, fmb_data *d, double rtol,
                        double atol, double t_stop, fmb_error *err) {
  if (!FMB_METHOD_IS_SUNDIALS(method)) {
    fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "integrator", "not a SUNDIALS method");
    return NULL;
  }
  fmb_stepper_options opt;
  fmb_stepper_options_default(&opt);
  opt.rtol = rtol;
  opt.atol = atol;
  opt.max_steps = 1000000; /* per output interval: generous, t_stop bounds the total work */
  opt.t_stop = t_stop;
  fmb_sun *s = calloc(1, sizeof *s);
  if (!s) {
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "integrator", "out of memory");
    return NULL;
  }
  s->m = m;
  s->d = d;
  if (!(s->s = fmb_stepper_create_with(method, fmb_model_nstate(m), &opt, err))) {
    free(s);
    return NULL;
  }
  return s;
}

fmb_status fmb_sun_advance(fmb_sun *s, double tout, fmb_error *err) {
  return fmb_advance(s->m, s->d, s->s, tout, err);
}

void fmb_sun_get_stats(const fmb_sun *s, fmb_sun_stats *st) {
  fmb_stepper_stats ss;
  fmb_stepper_get_stats(s->s, &ss);
  st->steps = ss.steps;
  st->rhs_evals = ss.rhs_evals;
  st->err_test_fails = ss.err_test_fails;
  st->nonlin_iters = ss.nonlin_iters;
  st->nonlin_fails = ss.nonlin_fails;
  st->jac_evals = ss.jac_evals;
  st->last_h = ss.last_step;
}

void fmb_sun_free(fmb_sun *s) {
  if (!s)
    return;
  fmb_stepper_free(s->s);
  free(s);
}
