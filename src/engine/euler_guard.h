/* The Euler-angle guard of the free hinge (eq. 18 is singular at beta = +-pi/2). */
#ifndef FLEXMB_ENGINE_EULER_GUARD_H
#define FLEXMB_ENGINE_EULER_GUARD_H

#include "flexmb/flexmb.h"

/* Between the states from and to, no free hinge's beta may pass through +-pi/2.
 * FMB_ERR_NUMERIC with err (may be NULL) naming the hinge and the time t, else FMB_OK. */
fmb_status fmbi_euler_band_check(const fmb_model *m, const double *from, const double *to, double t,
                                 fmb_error *err);

#endif
