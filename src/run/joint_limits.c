/* The joints' limits at a sample of a run (part of the health monitor, flexmb/run.h): a
 * revolute or prismatic hinge whose coordinate left its position limits [lower, upper], whose
 * rate exceeded its velocity limit, or whose generalized force exceeded its effort (a URDF
 * joint's actuator limits). The model does not enforce them (no joint stop, no rate limiter,
 * no saturation of the inputs), so the motion is the
 * model's, but not one the hardware can make: the run says so. Each joint is recorded once
 * per kind with the first time and the most extreme value, in the report's fixed arrays
 * (looked up by the hinge's name, which stays valid across a capture's model switch); a new
 * joint is a warning, or, with limits_stop, stops the run. Nothing is allocated. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "engine/model_internal.h"
#include "run/run_internal.h"
#include "util/errors.h"

/* How far v lies outside [lo, hi] (0 inside). */
static double beyond(double v, double lo, double hi) {
  return v > hi ? v - hi : (v < lo ? lo - v : 0.0);
}

/* Record joint name beyond [lo, hi] in kind with value v at time t; 1 if the joint is new for
 * that kind. */
static int record(fmb_joint_event *ev, int *n, int *dropped, const char *name,
                  fmb_joint_event_kind kind, double t, double v, double lo, double hi) {
  for (int k = 0; k < *n; k++)
    if (ev[k].kind == kind && !strcmp(ev[k].joint, name)) {
      if (beyond(v, lo, hi) > beyond(ev[k].value, ev[k].lower, ev[k].upper))
        ev[k].value = v;
      return 0;
    }
  if (*n == FMB_JOINT_EVENTS_MAX) /* full: counted, and one warning for them all */
    return (*dropped)++ == 0;
  fmb_joint_event *e = &ev[(*n)++];
  fmbi_copy_bounded(e->joint, sizeof e->joint, name);
  e->first_time = t, e->value = v, e->lower = lo, e->upper = hi, e->kind = kind;
  return 1;
}

/* A joint newly beyond: a warning, or the end of the run with limits_stop. */
static fmb_status report_new(fmbi_run *r, const char *name, const char *what, double v, double lo,
                             double hi, fmb_error *err) {
  fmb_health_report *h = &r->rep->health;
  double t = r->d->t;
  if (r->health.limits_stop)
    return fmbi_errorf_at(err, FMB_ERR_NUMERIC, t, name,
                          "joint %s %s [%g, %g]: %g (the model does not enforce it; "
                          "stopped by limits_stop)",
                          name, what, lo, hi, v);
  if (h->warnings++ == 0)
    snprintf(h->first_warning, sizeof h->first_warning, "joint %s %s [%g, %g] at t = %.6g s (%g)",
             name, what, lo, hi, t, v);
  return FMB_OK;
}

/* 1 if some 1-DOF hinge of m has an effort. */
static int any_effort(const fmb_model *m) {
  for (int j = 0; j < m->n; j++)
    if (m->hinge[j].nq == 1 && m->hinge[j].type != FMB_HINGE_FREE && m->hinge[j].effort > 0)
      return 1;
  return 0;
}

fmb_status fmbi_run_joint_limits_check(fmbi_run *r, fmb_error *err) {
  const fmb_model *m = r->m;
  fmb_data *d = r->d;
  fmb_health_report *h = &r->rep->health;
  int effort = any_effort(m);
  if (effort) /* the inputs at the sample's state (the last evaluation was a stage's) */
    fmbi_run_input_torques(m, d);
  fmb_status st = FMB_OK;
  for (int j = 0; j < m->n && st == FMB_OK; j++) {
    const fmbi_hinge *hj = &m->hinge[j];
    if (hj->nq != 1 || hj->type == FMB_HINGE_FREE)
      continue;
    double q = d->state[hj->qoff], lo = hj->lower, hi = hj->upper;
    if (hj->has_limits && beyond(q, lo, hi) > 0 &&
        record(h->joint_limits, &h->n_joint_limits, &h->joint_events_dropped, hj->name,
               FMB_JOINT_POSITION, d->t, q, lo, hi))
      st = report_new(r, hj->name, "left its position limits", q, lo, hi, err);
    double qd = d->state[m->nq + hj->yoff], vl = hj->velocity;
    if (st == FMB_OK && vl > 0 && fabs(qd) > vl &&
        record(h->joint_limits, &h->n_joint_limits, &h->joint_events_dropped, hj->name,
               FMB_JOINT_VELOCITY, d->t, qd, -vl, vl))
      st = report_new(r, hj->name, "exceeded its velocity limit", qd, -vl, vl, err);
    if (st != FMB_OK || !effort || !(hj->effort > 0))
      continue;
    /* the actuator's force: the input and, on a prescribed coordinate, the constraint's */
    double f = d->tau[hj->yoff] + d->lambda[hj->yoff], e = hj->effort;
    if (fabs(f) > e && record(h->effort_exceeded, &h->n_effort_exceeded, &h->joint_events_dropped,
                              hj->name, FMB_JOINT_EFFORT, d->t, f, -e, e))
      st = report_new(r, hj->name, "exceeded its effort", f, -e, e, err);
  }
  return st;
}
