/* The Euler-angle guard of the free hinge: a step may jump over the band where
 * |cos beta| is small, so the sign of cos beta is compared across the step. */
#include <math.h>

#include "engine/euler_guard.h"
#include "engine/model_internal.h"
#include "util/errors.h"

fmb_status fmbi_euler_band_check(const fmb_model *m, const double *from, const double *to, double t,
                                 fmb_error *err) {
  for (int j = 0; j < m->n; j++) {
    const fmbi_hinge *hj = &m->hinge[j];
    if (hj->type != FMB_HINGE_FREE || hj->attitude == FMB_ATTITUDE_QUATERNION)
      continue;
    double b0 = from[hj->qoff + 4], b1 = to[hj->qoff + 4];
    if (cos(b0) * cos(b1) <= 0.0)
      return fmbi_errorf_at(err, FMB_ERR_NUMERIC, t, hj->name,
                            "Euler-angle singularity: beta went from %.6f to %.6f rad, through "
                            "+-pi/2, where the x-y-z angles cannot represent the attitude",
                            b0, b1);
  }
  return FMB_OK;
}
