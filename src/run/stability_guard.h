/* The stability guard of the fixed-step integrators (internal). */
#ifndef FLEXMB_RUN_STABILITY_GUARD_H
#define FLEXMB_RUN_STABILITY_GUARD_H

#include "flexmb/flexmb.h"

/* Refuse a step dt that the explicit Runge-Kutta methods cannot integrate stably: omega dt
 * must stay below opt->max_omega_dt for every cantilever mode of the model and for the
 * highest vibration of the coupled system linearized at state (eq. 113 with the modal
 * stiffness). FMB_ERR_INPUT naming file, the body or "dt", and the largest stable step. */
fmb_status fmbi_stability_guard(const fmb_model *m, const fmb_options *opt, const double *state,
                                double dt, const char *file, fmb_error *err);

/* Highest angular frequency of the coupled system linearized at state: K x = omega^2 Z x with
 * Z the mass matrix and K = diag(omega_k^2) on the modal coordinates. 0 without modes. */
fmb_status fmbi_coupled_omega_max(const fmb_model *m, const fmb_options *opt, const double *state,
                                  double *omega_max, fmb_error *err);

/* The guard's workspace for a model and the options in use (a data of its own and LAPACK's),
 * so that a guard judged again and again allocates nothing: NULL with err on failure. */
typedef struct fmbi_guard_work fmbi_guard_work;
fmbi_guard_work *fmbi_guard_work_create(const fmb_model *m, const fmb_options *opt, fmb_error *err);
void fmbi_guard_work_free(fmbi_guard_work *w);
/* fmbi_stability_guard on a workspace (NULL: one of its own). */
fmb_status fmbi_stability_guard_with(const fmb_model *m, const fmb_options *opt,
                                     const double *state, double dt, const char *file,
                                     fmbi_guard_work *w, fmb_error *err);

#endif
