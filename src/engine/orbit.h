/* The orbit environment's tidal forces (internal; see orbit.c for the derivation). */
#ifndef FLEXMB_ENGINE_ORBIT_H
#define FLEXMB_ENGINE_ORBIT_H

#include "engine/model_internal.h"

/* Body j's generalized tidal force f (dim_j: force at its origin, torque, modal forces;
 * inertial components) for the radial direction R, at d's kinematics and state. */
void fmbi_orbit_body_force(const fmb_model *m, fmb_data *d, int j, const double R[3], double *f);
/* Every body's tidal force at time t added to its f_j (eq. 87's f^o), after the body terms;
 * their power into d->power_orbit. Only when d->opt.orbit_mean_motion > 0. */
void fmbi_orbit_forces(const fmb_model *m, fmb_data *d, double t);

#endif
