/* The adaptive integrators, on a generic right-hand side, through SUNDIALS: CVODE
 * (variable-order BDF or Adams-Moulton, Newton iteration with a dense LU and a
 * difference-quotient Jacobian) and ARKODE (ERKStep: adaptive explicit Runge-Kutta;
 * ARKStep: adaptive diagonally implicit Runge-Kutta, same linear algebra as CVODE). On the
 * multibody state (advance.c) they are the independent route of the verification
 * (docs/verification.md): the right-hand side is the same fmb_forward, the time
 * discretization shares nothing with the Gill path.
 *
 * Output at the requested times is SUNDIALS' dense output (CV_NORMAL / ARK_NORMAL: the
 * solver steps past t_out and interpolates back with its own interpolant), so the output
 * grid does not constrain the internal step. The solver starts (CVodeInit, ERKStepCreate,
 * ARKStepCreate) at the first advance and restarts (*ReInit) when the caller's (t, y, f,
 * user) is not where the last advance left off, or after a reset. SUNDIALS allocates when
 * it starts; the fixed-step no-allocation rule does not apply here. Messages SUNDIALS would
 * print go to the error record instead (the library never prints). */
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

#include "integrate/stepper.h"
#include "util/errors.h"

enum { KIND_CVODE, KIND_ERK, KIND_ARK };

typedef struct sun {
  fmb_method method;
  int kind;
  int n;
  fmb_stepper_options opt;
  SUNContext ctx;
  N_Vector y; /* the state SUNDIALS integrates; after an advance, its output */
  SUNMatrix A;
  SUNLinearSolver LS;
  void *mem; /* NULL until the first start */
  /* the problem and where the last advance left it */
  fmb_rhs_fn f;
  void *user;
  double t_cur, dir;
  int need_restart;
  /* the current advance */
  int rhs_rc;        /* the last non-zero status of f (0: none) */
  double rhs_t;      /* its time */
  char sun_msg[512]; /* the last message of SUNDIALS' error handler */
  /* statistics */
  fmb_stepper_stats before; /* counters of the runs before the last restart */
} sun;

const char *fmbi_sundials_solver_name(fmb_method method) {
  return method == FMB_METHOD_ARKODE_ERK    ? "ARKODE/ERKStep"
         : method == FMB_METHOD_ARKODE_DIRK ? "ARKODE/ARKStep"
                                            : "CVODE";
}

/* f(t, y, ydot, user) in SUNDIALS' shape. A positive status is recoverable: the solver
 * retries with a smaller step, because a trial state of a Newton iteration or a rejected
 * step may be far off the solution; when the failure persists it gives up. */
static int sun_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  sun *s = user;
  int rc = s->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), s->user);
  if (rc != 0) {
    s->rhs_rc = rc;
    s->rhs_t = t;
  }
  return rc;
}

static void sun_errhandler(int code, const char *module, const char *function, char *msg,
                           void *user) {
  sun *s = user;
  (void)code;
  snprintf(s->sun_msg, sizeof s->sun_msg, "%s (%s): %s", function ? function : "?",
           module ? module : "?", msg ? msg : "");
}

static void free_mem(sun *s) {
  if (!s->mem)
    return;
  if (s->kind == KIND_CVODE)
    CVodeFree(&s->mem);
  else if (s->kind == KIND_ERK)
    ERKStepFree(&s->mem);
  else
    ARKStepFree(&s->mem);
  s->mem = NULL;
}

static void sun_free(void *content) {
  sun *s = content;
  if (!s)
    return;
  free_mem(s);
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
      fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "integrator",                                        \
                 "%s set-up failed: %s returned %d%s%s", fmbi_sundials_solver_name(s->method),     \
                 #call, flag_, s->sun_msg[0] ? ": " : "", s->sun_msg);                             \
      goto fail;                                                                                   \
    }                                                                                              \
  } while (0)

void *fmbi_sundials_create(fmb_method method, int n, const fmb_stepper_options *opt,
                           fmb_error *err) {
  sun *s = calloc(1, sizeof *s);
  if (!s) {
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "integrator", "out of memory");
    return NULL;
  }
  s->method = method;
  s->kind = method == FMB_METHOD_ARKODE_ERK    ? KIND_ERK
            : method == FMB_METHOD_ARKODE_DIRK ? KIND_ARK
                                               : KIND_CVODE;
  s->n = n;
  s->opt = *opt;
  SETUP(SUNContext_Create(NULL, &s->ctx));
  s->y = N_VNew_Serial((sunindextype)n, s->ctx);
  if (s->y && s->kind != KIND_ERK) { /* the implicit methods' Newton iteration */
    s->A = SUNDenseMatrix((sunindextype)n, (sunindextype)n, s->ctx);
    s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->ctx) : NULL;
  }
  if (!s->y || (s->kind != KIND_ERK && !s->LS)) {
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "integrator", "out of memory for %s",
               fmbi_sundials_solver_name(method));
    goto fail;
  }
  return s;
fail:
  sun_free(s);
  return NULL;
}

/* The first start: the solver, its options and its initial state (t, s->y). */
static fmb_status first_start(sun *s, double t, fmb_error *err) {
  const fmb_stepper_options *o = &s->opt;
  switch (s->kind) {
  case KIND_CVODE:
    s->mem = CVodeCreate(s->method == FMB_METHOD_CVODE_BDF ? CV_BDF : CV_ADAMS, s->ctx);
    if (!s->mem)
      SETUP(-1);
    SETUP(CVodeSetErrHandlerFn(s->mem, sun_errhandler, s));
    SETUP(CVodeInit(s->mem, sun_rhs, t, s->y));
    SETUP(CVodeSetUserData(s->mem, s));
    SETUP(CVodeSStolerances(s->mem, o->rtol, o->atol));
    /* Newton with a dense LU and CVODE's difference-quotient Jacobian (no CVodeSetJacFn):
     * for Adams as well, since the modal frequencies make fixed-point iteration slow */
    SETUP(CVodeSetLinearSolver(s->mem, s->LS, s->A));
    SETUP(CVodeSetMaxNumSteps(s->mem, o->max_steps));
    if (o->max_step > 0)
      SETUP(CVodeSetMaxStep(s->mem, o->max_step));
    if (isfinite(o->t_stop))
      SETUP(CVodeSetStopTime(s->mem, o->t_stop));
    break;
  case KIND_ERK:
    s->mem = ERKStepCreate(sun_rhs, t, s->y, s->ctx);
    if (!s->mem)
      SETUP(-1);
    SETUP(ERKStepSetErrHandlerFn(s->mem, sun_errhandler, s));
    SETUP(ERKStepSetUserData(s->mem, s));
    SETUP(ERKStepSStolerances(s->mem, o->rtol, o->atol));
    SETUP(ERKStepSetOrder(s->mem, 4));
    SETUP(ERKStepSetMaxNumSteps(s->mem, o->max_steps));
    if (o->max_step > 0)
      SETUP(ERKStepSetMaxStep(s->mem, o->max_step));
    if (isfinite(o->t_stop))
      SETUP(ERKStepSetStopTime(s->mem, o->t_stop));
    break;
  default:
    /* fully implicit: the whole right-hand side is the implicit part fi */
    s->mem = ARKStepCreate(NULL, sun_rhs, t, s->y, s->ctx);
    if (!s->mem)
      SETUP(-1);
    SETUP(ARKStepSetErrHandlerFn(s->mem, sun_errhandler, s));
    SETUP(ARKStepSetUserData(s->mem, s));
    SETUP(ARKStepSStolerances(s->mem, o->rtol, o->atol));
    SETUP(ARKStepSetOrder(s->mem, 4));
    SETUP(ARKStepSetLinearSolver(s->mem, s->LS, s->A));
    /* a fresh Newton matrix every step: with ARKStep's default reuse (up to 20 steps) the
     * DIRK's global error does not follow rtol (1.4e-3 at rtol 1e-6 on an oscillator) */
    SETUP(ARKStepSetLSetupFrequency(s->mem, 1));
    SETUP(ARKStepSetMaxNumSteps(s->mem, o->max_steps));
    if (o->max_step > 0)
      SETUP(ARKStepSetMaxStep(s->mem, o->max_step));
    if (isfinite(o->t_stop))
      SETUP(ARKStepSetStopTime(s->mem, o->t_stop));
    break;
  }
  return FMB_OK;
fail:
  free_mem(s); /* the next advance starts afresh */
  return err->status;
}

static void solver_stats(const sun *s, fmb_stepper_stats *st);

/* A restart at (t, s->y) keeping the options; the counters so far are kept aside. */
static fmb_status restart(sun *s, double t, fmb_error *err) {
  fmb_stepper_stats now;
  solver_stats(s, &now);
  fmb_stepper_stats *b = &s->before;
  b->steps += now.steps;
  b->rhs_evals += now.rhs_evals;
  b->err_test_fails += now.err_test_fails;
  b->nonlin_iters += now.nonlin_iters;
  b->nonlin_fails += now.nonlin_fails;
  b->jac_evals += now.jac_evals;
  if (now.steps > 0)
    b->last_step = now.last_step;
  b->restarts++;
  const fmb_stepper_options *o = &s->opt;
  if (s->kind == KIND_CVODE) {
    SETUP(CVodeReInit(s->mem, t, s->y));
    if (isfinite(o->t_stop))
      SETUP(CVodeSetStopTime(s->mem, o->t_stop));
  } else if (s->kind == KIND_ERK) {
    SETUP(ERKStepReInit(s->mem, sun_rhs, t, s->y));
    if (isfinite(o->t_stop))
      SETUP(ERKStepSetStopTime(s->mem, o->t_stop));
  } else {
    SETUP(ARKStepReInit(s->mem, NULL, sun_rhs, t, s->y));
    if (isfinite(o->t_stop))
      SETUP(ARKStepSetStopTime(s->mem, o->t_stop));
  }
  return FMB_OK;
fail:
  free_mem(s);
  return err->status;
}

#undef SETUP

/* Start, or restart, the solver at the caller's (t, y). */
static fmb_status start(sun *s, double t, const double *y, fmb_error *err) {
  memcpy(N_VGetArrayPointer(s->y), y, sizeof(double) * (size_t)s->n);
  s->sun_msg[0] = '\0';
  fmb_status st = s->mem ? restart(s, t, err) : first_start(s, t, err);
  s->sun_msg[0] = '\0';
  return st;
}

/* The solver stopped with flag < 0: the time it reached and the cause. */
static fmb_status failure(const sun *s, int flag, fmb_error *err) {
  sunrealtype tcur = s->t_cur;
  if (s->kind == KIND_CVODE)
    CVodeGetCurrentTime(s->mem, &tcur);
  else if (s->kind == KIND_ERK)
    ERKStepGetCurrentTime(s->mem, &tcur);
  else
    ARKStepGetCurrentTime(s->mem, &tcur);
  const char *name = fmbi_sundials_solver_name(s->method);
  if (s->rhs_rc < 0)
    return fmbi_errorf_at(err, FMB_ERR_NUMERIC, tcur, "integrator",
                          "%s stopped at t = %.9g s: the right-hand side failed unrecoverably "
                          "(it returned %d at t = %.9g s)",
                          name, tcur, s->rhs_rc, s->rhs_t);
  if (s->rhs_rc != 0)
    return fmbi_errorf_at(err, FMB_ERR_NUMERIC, tcur, "integrator",
                          "%s gave up at t = %.9g s after repeated right-hand-side failures (the "
                          "last returned %d at t = %.9g s)",
                          name, tcur, s->rhs_rc, s->rhs_t);
  return fmbi_errorf_at(err, FMB_ERR_NUMERIC, tcur, "integrator",
                        "%s failed at t = %.9g s (flag %d): %s", name, tcur, flag,
                        s->sun_msg[0] ? s->sun_msg : "no message");
}

static fmb_status sun_advance(void *content, fmb_rhs_fn f, void *user, double t, double t_out,
                              double *y, fmb_error *err) {
  sun *s = content;
  if (t_out == t)
    return FMB_OK;
  double dir = t_out > t ? 1.0 : -1.0;
  /* the history goes on only from where the last advance left off */
  int fresh = !s->mem || s->need_restart || f != s->f || user != s->user || t != s->t_cur ||
              dir != s->dir ||
              memcmp(y, N_VGetArrayPointer(s->y), sizeof(double) * (size_t)s->n) != 0;
  s->f = f;
  s->user = user;
  if (fresh) {
    s->need_restart = 1;
    fmb_status st = start(s, t, y, err);
    if (st != FMB_OK)
      return st;
    s->need_restart = 0;
    s->t_cur = t;
    s->dir = dir;
  }
  s->rhs_rc = 0;
  s->sun_msg[0] = '\0';
  sunrealtype tret = t;
  int flag;
  if (s->kind == KIND_CVODE)
    flag = CVode(s->mem, t_out, s->y, &tret, CV_NORMAL);
  else if (s->kind == KIND_ERK)
    flag = ERKStepEvolve(s->mem, t_out, s->y, &tret, ARK_NORMAL);
  else
    flag = ARKStepEvolve(s->mem, t_out, s->y, &tret, ARK_NORMAL);
  if (flag < 0) {
    s->need_restart = 1; /* s->y is no output: the next advance restarts from the caller's */
    return failure(s, flag, err);
  }
  memcpy(y, N_VGetArrayPointer(s->y), sizeof(double) * (size_t)s->n);
  s->t_cur = t_out;
  return FMB_OK;
}

static void sun_reset(void *content) {
  sun *s = content;
  s->need_restart = 1;
}

/* The counters of the solver since its last (re)start. */
static void solver_stats(const sun *s, fmb_stepper_stats *st) {
  memset(st, 0, sizeof *st);
  if (!s->mem)
    return;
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
  st->last_step = h;
}

static void sun_get_stats(const void *content, fmb_stepper_stats *st) {
  const sun *s = content;
  solver_stats(s, st);
  const fmb_stepper_stats *b = &s->before;
  st->steps += b->steps;
  st->rhs_evals += b->rhs_evals;
  st->err_test_fails += b->err_test_fails;
  st->nonlin_iters += b->nonlin_iters;
  st->nonlin_fails += b->nonlin_fails;
  st->jac_evals += b->jac_evals;
  st->restarts = b->restarts;
  if (st->steps == b->steps)
    st->last_step = b->last_step; /* no step since the last restart */
}

const fmbi_stepper_ops fmbi_sundials_ops = {sun_advance, sun_reset, sun_get_stats, sun_free};
