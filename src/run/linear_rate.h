/* The fastest rate of the linearized motion (internal; linear_rate.c). */
#ifndef FLEXMB_RUN_LINEAR_RATE_H
#define FLEXMB_RUN_LINEAR_RATE_H

#include "flexmb/flexmb.h"

/* Largest |lambda| of the Jacobian of the first-order motion at (t, state), with d's inputs
 * and prescribed motion. Uses d's workspace only (its state and time are left as they are). */
fmb_status fmb_linear_rate_max(const fmb_model *m, fmb_data *d, double t, const double *state,
                               double *rate, fmb_error *err);

/* Models up to this many coordinates are linearized before a fixed-step run (the cost grows
 * as ny^3: about 1 ms at 29 coordinates). */
#define FMB_LINEAR_RATE_MAX_NY 150

#endif
