/* The fastest rate of the linearized motion (linear_rate.c): fmb_linear_rate_max and
 * FMB_LINEAR_RATE_MAX_NY are public (flexmb/run.h). */
#ifndef FLEXMB_RUN_LINEAR_RATE_H
#define FLEXMB_RUN_LINEAR_RATE_H

#include "flexmb/run.h"

#endif
