/* The SUNDIALS bridge: CVODE (variable-order BDF or Adams-Moulton, Newton iteration with a
 * dense LU and a difference-quotient Jacobian) and ARKODE (ERKStep: adaptive explicit
 * Runge-Kutta; ARKStep: adaptive diagonally implicit Runge-Kutta, same linear algebra as
 * CVODE), integrating the multibody state of eq. 108 to tight tolerances. These are the
 * independent route of the verification (docs/verification.md): the right-hand side is the
 * same fmb_forward, the time discretization shares nothing with the Gill path.
 *
 * Output at the requested times is SUNDIALS' dense output (CV_NORMAL / ARK_NORMAL: the
 * solver steps past tout and interpolates back with its own interpolant), so the output
 * grid does not constrain the internal step. SUNDIALS allocates internally; the Gill path's
 * no-allocation rule does not apply here. Messages SUNDIALS would print go to the error
 * record instead (the library never prints). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/model_internal.h"
#include "util/errors.h"
#include "engine/euler_guard.h"
#include "integrate/sundials.h"

enum { KIND_CVODE, KIND_ERK, KIND_ARK };

struct fmb_sun {
  fmb_method method;
  int kind;
  const fmb_model *m;
  fmb_data *d;
  SUNContext ctx;
  N_Vector y;
  SUNMatrix A;
  SUNLinearSolver LS;
  void *mem;
  fmb_error rhs_err; /* the last right-hand-side failure (time and cause) */
  int rhs_failed;
  char sun_msg[512]; /* the last message of SUNDIALS' error handler */
};

static const char *solver_name(const fmb_sun *s) {
  return s->kind == KIND_CVODE ? "CVODE"
         : s->kind == KIND_ERK ? "ARKODE/ERKStep"
                               : "ARKODE/ARKStep";
}

static fmb_status fail(fmb_error *err, fmb_status st, double t, const char *where,
                       const char *msg) {
  fmb_errorf(err, st, "", 0, where, "%s", msg);
  err->time = t;
  return st;
}

/* f(t, y, ydot, user) in SUNDIALS' shape: fmb_forward. A numerical failure (singular Z, the
 * Euler-angle guard, non-finite values) is recoverable: the solver retries with a smaller
 * step, because a trial state of a Newton iteration or a rejected step may be far off the
 * solution; when the failure persists the solver gives up and the cause is reported. */
static int sun_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  fmb_sun *s = user;
  fmb_status st =
      fmb_forward(s->m, s->d, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), &s->rhs_err);
  if (st == FMB_OK)
    return 0;
  s->rhs_failed = 1;
  return st == FMB_ERR_NUMERIC ? 1 : -1;
}

static void sun_errhandler(int code, const char *module, const char *function, char *msg,
                           void *user) {
  fmb_sun *s = user;
  (void)code;
  snprintf(s->sun_msg, sizeof s->sun_msg, "%s (%s): %s", function ? function : "?",
           module ? module : "?", msg ? msg : "");
}

void fmb_sun_free(fmb_sun *s) {
  if (!s)
    return;
  if (s->mem) {
    if (s->kind == KIND_CVODE)
      CVodeFree(&s->mem);
    else if (s->kind == KIND_ERK)
      ERKStepFree(&s->mem);
    else
      ARKStepFree(&s->mem);
  }
  if (s->LS)
    SUNLinSolFree(s->LS);
  if (s->A)
    SUNMatDestroy(s->A);
  if (s->y)
    N_VDestroy(s->y);
  if (s->ctx)
    SUNContext_Free(&s->ctx);
  free(s);
}

/* Checks a SUNDIALS set-up call; flag < 0 is a failure. */
#define SETUP(call)                                                                                \
  do {                                                                                             \
    int flag_ = (call);                                                                            \
    if (flag_ < 0) {                                                                               \
      snprintf(msg, sizeof msg, "%s set-up failed: %s returned %d%s%s", solver_name(s), #call,     \
               flag_, s->sun_msg[0] ? ": " : "", s->sun_msg);                                      \
      fail(err, FMB_ERR_INPUT, NAN, "integrator", msg);                                            \
      fmb_sun_free(s);                                                                             \
      return NULL;                                                                                 \
    }                                                                                              \
  } while (0)

fmb_sun *fmb_sun_create(fmb_method method, const fmb_model *m, fmb_data *d, double rtol,
                        double atol, double t_stop, fmb_error *err) {
  char msg[900];
  if (!FMB_METHOD_IS_SUNDIALS(method)) {
    fail(err, FMB_ERR_INPUT, NAN, "integrator", "not a SUNDIALS method");
    return NULL;
  }
  if (!(rtol > 0) || !(atol > 0) || !isfinite(rtol) || !isfinite(atol)) {
    snprintf(msg, sizeof msg, "rtol and atol must be finite and > 0, got rtol = %g, atol = %g",
             rtol, atol);
    fail(err, FMB_ERR_INPUT, NAN, "rtol", msg);
    return NULL;
  }
  fmb_sun *s = calloc(1, sizeof *s);
  if (!s) {
    fail(err, FMB_ERR_NOMEM, NAN, "integrator", "out of memory");
    return NULL;
  }
  s->method = method;
  s->kind = method == FMB_METHOD_ARKODE_ERK    ? KIND_ERK
            : method == FMB_METHOD_ARKODE_DIRK ? KIND_ARK
                                               : KIND_CVODE;
  s->m = m;
  s->d = d;
  fmb_error_clear(&s->rhs_err);
  int n = m->nstate;
  SETUP(SUNContext_Create(NULL, &s->ctx));
  s->y = N_VNew_Serial((sunindextype)n, s->ctx);
  if (!s->y)
    SETUP(-1);
  memcpy(N_VGetArrayPointer(s->y), d->state, sizeof(double) * (size_t)n);
  int implicit = s->kind != KIND_ERK;
  if (implicit) {
    s->A = SUNDenseMatrix((sunindextype)n, (sunindextype)n, s->ctx);
    s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->ctx) : NULL;
    if (!s->LS)
      SETUP(-1);
  }
  /* mxstep per output interval: generous, the run's own t_final bounds the total work */
  const long max_steps = 1000000;
  switch (s->kind) {
  case KIND_CVODE:
    s->mem = CVodeCreate(method == FMB_METHOD_CVODE_BDF ? CV_BDF : CV_ADAMS, s->ctx);
    if (!s->mem)
      SETUP(-1);
    SETUP(CVodeSetErrHandlerFn(s->mem, sun_errhandler, s));
    SETUP(CVodeInit(s->mem, sun_rhs, d->t, s->y));
    SETUP(CVodeSetUserData(s->mem, s));
    SETUP(CVodeSStolerances(s->mem, rtol, atol));
    /* Newton with a dense LU and CVODE's difference-quotient Jacobian (no CVodeSetJacFn):
     * for Adams as well, since the modal frequencies make fixed-point iteration slow */
    SETUP(CVodeSetLinearSolver(s->mem, s->LS, s->A));
    SETUP(CVodeSetMaxNumSteps(s->mem, max_steps));
    SETUP(CVodeSetStopTime(s->mem, t_stop));
    break;
  case KIND_ERK:
    s->mem = ERKStepCreate(sun_rhs, d->t, s->y, s->ctx);
    if (!s->mem)
      SETUP(-1);
    SETUP(ERKStepSetErrHandlerFn(s->mem, sun_errhandler, s));
    SETUP(ERKStepSetUserData(s->mem, s));
    SETUP(ERKStepSStolerances(s->mem, rtol, atol));
    SETUP(ERKStepSetOrder(s->mem, 4));
    SETUP(ERKStepSetMaxNumSteps(s->mem, max_steps));
    SETUP(ERKStepSetStopTime(s->mem, t_stop));
    break;
  default:
    /* fully implicit: the whole right-hand side is the implicit part fi */
    s->mem = ARKStepCreate(NULL, sun_rhs, d->t, s->y, s->ctx);
    if (!s->mem)
      SETUP(-1);
    SETUP(ARKStepSetErrHandlerFn(s->mem, sun_errhandler, s));
    SETUP(ARKStepSetUserData(s->mem, s));
    SETUP(ARKStepSStolerances(s->mem, rtol, atol));
    SETUP(ARKStepSetOrder(s->mem, 4));
    SETUP(ARKStepSetLinearSolver(s->mem, s->LS, s->A));
    SETUP(ARKStepSetMaxNumSteps(s->mem, max_steps));
    SETUP(ARKStepSetStopTime(s->mem, t_stop));
    break;
  }
  s->sun_msg[0] = '\0';
  return s;
}

fmb_status fmb_sun_advance(fmb_sun *s, double tout, fmb_error *err) {
  const fmb_model *m = s->m;
  fmb_data *d = s->d;
  sunrealtype tret = d->t;
  s->rhs_failed = 0;
  s->sun_msg[0] = '\0';
  int flag;
  if (s->kind == KIND_CVODE)
    flag = CVode(s->mem, tout, s->y, &tret, CV_NORMAL);
  else if (s->kind == KIND_ERK)
    flag = ERKStepEvolve(s->mem, tout, s->y, &tret, ARK_NORMAL);
  else
    flag = ARKStepEvolve(s->mem, tout, s->y, &tret, ARK_NORMAL);
  if (flag < 0) {
    char msg[1400];
    double tcur = tret;
    if (s->kind == KIND_CVODE)
      CVodeGetCurrentTime(s->mem, &tcur);
    else if (s->kind == KIND_ERK)
      ERKStepGetCurrentTime(s->mem, &tcur);
    else
      ARKStepGetCurrentTime(s->mem, &tcur);
    if (s->rhs_failed && s->rhs_err.status != FMB_OK) {
      /* the cause is the dynamics (singular Z, Euler-angle guard, ...): keep its words */
      *err = s->rhs_err;
      size_t len = strlen(err->msg);
      snprintf(err->msg + len, sizeof err->msg - len,
               " (%s gave up at t = %.9g s after repeated right-hand-side failures)",
               solver_name(s), tcur);
      if (!isfinite(err->time))
        err->time = tcur;
    } else {
      snprintf(msg, sizeof msg, "%s failed at t = %.9g s (flag %d): %s", solver_name(s), tcur, flag,
               s->sun_msg[0] ? s->sun_msg : "no message");
      fail(err, FMB_ERR_NUMERIC, tcur, "integrator", msg);
    }
    return FMB_ERR_NUMERIC;
  }
  const double *y = N_VGetArrayPointer(s->y);
  /* as in fmb_step: passing through beta = +-pi/2 between two output times is the Euler-angle
   * singularity of eq. 18, not tolerated even if no right-hand side was evaluated there */
  fmb_status st = fmb_euler_band_check(m, d->state, y, tout, err);
  if (st != FMB_OK)
    return st;
  for (int i = 0; i < m->nstate; i++)
    d->state[i] = y[i];
  d->t = tout;
  return FMB_OK;
}

void fmb_sun_get_stats(const fmb_sun *s, fmb_sun_stats *st) {
  memset(st, 0, sizeof *st);
  long v = 0, v2 = 0;
  sunrealtype h = 0;
  if (s->kind == KIND_CVODE) {
    CVodeGetNumSteps(s->mem, &st->steps);
    CVodeGetNumRhsEvals(s->mem, &st->rhs_evals);
    if (CVodeGetNumLinRhsEvals(s->mem, &v) == CV_SUCCESS)
      st->rhs_evals += v;
    CVodeGetNumErrTestFails(s->mem, &st->err_test_fails);
    CVodeGetNumNonlinSolvIters(s->mem, &st->nonlin_iters);
    CVodeGetNumNonlinSolvConvFails(s->mem, &st->nonlin_fails);
    CVodeGetNumJacEvals(s->mem, &st->jac_evals);
    CVodeGetLastStep(s->mem, &h);
  } else if (s->kind == KIND_ERK) {
    ERKStepGetNumSteps(s->mem, &st->steps);
    ERKStepGetNumRhsEvals(s->mem, &st->rhs_evals);
    ERKStepGetNumErrTestFails(s->mem, &st->err_test_fails);
    ERKStepGetLastStep(s->mem, &h);
  } else {
    ARKStepGetNumSteps(s->mem, &st->steps);
    ARKStepGetNumRhsEvals(s->mem, &v, &v2); /* explicit part is absent: v = 0 */
    st->rhs_evals = v + v2;
    if (ARKStepGetNumLinRhsEvals(s->mem, &v) == ARK_SUCCESS)
      st->rhs_evals += v;
    ARKStepGetNumErrTestFails(s->mem, &st->err_test_fails);
    ARKStepGetNumNonlinSolvIters(s->mem, &st->nonlin_iters);
    ARKStepGetNumNonlinSolvConvFails(s->mem, &st->nonlin_fails);
    ARKStepGetNumJacEvals(s->mem, &st->jac_evals);
    ARKStepGetLastStep(s->mem, &h);
  }
  st->last_h = h;
}
