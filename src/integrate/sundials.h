/* Internal: the SUNDIALS bridge (CVODE BDF/Adams, ARKODE ERK/DIRK) as the run driver used it
 * before the public stepper (fmb_stepper_create_with, fmb_advance, fmb_stepper_get_stats in
 * flexmb.h) could run those methods; a thin layer over it (sun_compat.c), kept until the run
 * driver switches. The right-hand side is fmb_forward; the state vector is the whole
 * integrated state [y; ẏ; work_in; work_damp]. */
#ifndef FLEXMB_SUNDIALS_INTEGRATORS_H
#define FLEXMB_SUNDIALS_INTEGRATORS_H

#include "flexmb/flexmb.h"

typedef struct fmb_sun fmb_sun;

/* Solver statistics, cumulative since fmb_sun_create. */
typedef struct fmb_sun_stats {
  long steps;          /* internal steps */
  long rhs_evals;      /* right-hand-side evaluations, Jacobian difference quotients included */
  long err_test_fails; /* local error test failures */
  long nonlin_iters;   /* nonlinear (Newton) iterations; 0 for explicit methods */
  long nonlin_fails;   /* nonlinear solver convergence failures */
  long jac_evals;      /* difference-quotient Jacobian evaluations */
  double last_h;       /* last internal step size (s) */
} fmb_sun_stats;

/* Set up the integrator for d (it starts from d's time and state at the first advance).
 * Inputs and prescribed motion are those set on d. t_stop: never step past it. NULL on
 * error. */
fmb_sun *fmb_sun_create(fmb_method method, const fmb_model *m, fmb_data *d, double rtol,
                        double atol, double t_stop, fmb_error *err);
/* Integrate to tout and put the dense-output state there into d (d->t = tout). On failure,
 * d keeps the last state reached at an output time and err names the time and the cause. */
fmb_status fmb_sun_advance(fmb_sun *s, double tout, fmb_error *err);
void fmb_sun_get_stats(const fmb_sun *s, fmb_sun_stats *stats);
void fmb_sun_free(fmb_sun *s);

#endif
