/* The actuators of the spec compiled (fmb_actuator_spec -> fmbi_actuator), after the layout:
 * each judged once here (a wheel: its hinge a revolute hinge of the model, its limits and
 * friction finite and >= 0), located at its entry's line. A wheel's axis is taken in its
 * compiled body's frame from the hinge (D_j0 times the axis in the rotor's frame), so a body
 * welded into another carries its wheels along. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "compiler/compile_internal.h"
#include "util/vec3.h"

static fmb_status check_nonneg(fmbi_compile *c, const fmb_actuator_spec *s, const char *field,
                               double v) {
  if (isfinite(v) && v >= 0)
    return FMB_OK;
  return fmbi_compile_fail(c, s->line, s->name,
                           "%s of actuator '%s' must be finite and >= 0, got %g", field, s->name,
                           v);
}

static fmb_status compile_wheel(fmbi_compile *c, const fmb_actuator_spec *s, fmbi_actuator *a) {
  const fmb_model *m = c->m;
  int j = fmb_model_find_hinge(m, s->hinge);
  if (j < 0 || strcmp(m->hinge[j].name, s->hinge) != 0)
    return fmbi_compile_fail(c, s->line, s->name,
                             "wheel '%s' names hinge '%s', which the model does not have (a "
                             "wheel's rotor turns on a revolute hinge of its own)",
                             s->name, s->hinge);
  const fmbi_hinge *h = &m->hinge[j];
  if (h->type != FMB_HINGE_REVOLUTE || h->parent < 0 || m->body[j].nmodes > 0)
    return fmbi_compile_fail(c, s->line, s->name,
                             "wheel '%s': hinge '%s' must be a revolute hinge of a rigid rotor on "
                             "a moving body",
                             s->name, s->hinge);
  fmb_status st;
  if ((st = check_nonneg(c, s, "torque_max", s->torque_max)) ||
      (st = check_nonneg(c, s, "speed_max", s->speed_max)) ||
      (st = check_nonneg(c, s, "viscous", s->viscous)) ||
      (st = check_nonneg(c, s, "coulomb", s->coulomb)))
    return st;
  if (!(isfinite(s->inertia) && s->inertia > 0))
    return fmbi_compile_fail(c, s->line, s->name,
                             "inertia of wheel '%s' must be finite and > 0, got %g", s->name,
                             s->inertia);
  if (s->coulomb > 0 && !(isfinite(s->coulomb_band) && s->coulomb_band > 0))
    return fmbi_compile_fail(c, s->line, s->name,
                             "coulomb_band of wheel '%s' must be finite and > 0 with Coulomb "
                             "friction, got %g",
                             s->name, s->coulomb_band);
  /* an axisymmetric rotor with its centroid on the axis: its spin then changes neither its
   * inertia nor its centroid, so the dynamics do not depend on its angle (the health monitor
   * leaves its spin out of the rotation per step, run_health.c) */
  const fmbi_body *rb = &m->body[j];
  const double *ax = h->axis; /* in the rotor's frame */
  double Ja[3], ct[3];
  m3_mulv(Ja, rb->J0, ax);
  double ia = v3_dot(ax, Ja), It = 0.5 * (m3_trace(rb->J0) - ia);
  double dev = 0, scale = fabs(ia) + fabs(It);
  for (int r = 0; r < 3; r++)
    for (int q = 0; q < 3; q++)
      dev = fmax(dev, fabs(rb->J0[3 * r + q] - (It * (r == q) + (ia - It) * ax[r] * ax[q])));
  v3_cross(ct, ax, rb->S0);
  if (dev > 1e-9 * scale || v3_dot(ct, ct) > 1e-18 * rb->mass * rb->mass)
    return fmbi_compile_fail(c, s->line, s->name,
                             "wheel '%s': its rotor (body '%s') must be symmetric about its axis "
                             "with its centroid on it (inertia J a a^T + J_t (E - a a^T) about "
                             "the hinge point, as fmb_model_spec_add_wheel makes it)",
                             s->name, rb->name);
  a->hinge = j;
  a->body = h->parent;
  a->yoff = h->yoff;
  m3_mulv(a->axis, h->D0, h->axis); /* the rotor's axis in its body's frame */
  a->inertia = s->inertia;
  a->torque_max = s->torque_max;
  a->speed_max = s->speed_max;
  a->viscous = s->viscous;
  a->coulomb = s->coulomb;
  a->band = s->coulomb > 0 ? s->coulomb_band : 1;
  return FMB_OK;
}

/* A joint motor: its joint a revolute hinge of the model with no other motor, gear >= 1,
 * rotor inertia >= 0; N^2 J_r goes into the hinge's armature. */
static fmb_status compile_motor(fmbi_compile *c, const fmb_actuator_spec *s, fmbi_actuator *a) {
  fmb_model *m = c->m;
  int j = fmb_model_find_hinge(m, s->hinge);
  if (j < 0 || m->hinge[j].type != FMB_HINGE_REVOLUTE)
    return fmbi_compile_fail(c, s->line, s->name,
                             "motor '%s' names joint '%s', which is %s (a motor drives a revolute "
                             "joint)",
                             s->name, s->hinge, j < 0 ? "no hinge of the model" : "not revolute");
  fmbi_hinge *h = &m->hinge[j];
  fmb_status st;
  if ((st = check_nonneg(c, s, "torque_max", s->torque_max)) ||
      (st = check_nonneg(c, s, "speed_max", s->speed_max)) ||
      (st = check_nonneg(c, s, "viscous", s->viscous)) ||
      (st = check_nonneg(c, s, "coulomb", s->coulomb)) ||
      (st = check_nonneg(c, s, "rotor_inertia", s->rotor_inertia)))
    return st;
  if (!(isfinite(s->gear) && s->gear >= 1))
    return fmbi_compile_fail(c, s->line, s->name,
                             "gear of motor '%s' must be finite and >= 1, got %g", s->name,
                             s->gear);
  if (s->coulomb > 0 && !(isfinite(s->coulomb_band) && s->coulomb_band > 0))
    return fmbi_compile_fail(c, s->line, s->name,
                             "coulomb_band of motor '%s' must be finite and > 0 with Coulomb "
                             "friction, got %g",
                             s->name, s->coulomb_band);
  a->hinge = j;
  a->body = h->parent;
  a->yoff = h->yoff;
  m3_mulv(a->axis, h->D0, h->axis);
  a->inertia = s->rotor_inertia;
  a->torque_max = s->torque_max;
  a->speed_max = s->speed_max;
  a->viscous = s->viscous;
  a->coulomb = s->coulomb;
  a->band = s->coulomb > 0 ? s->coulomb_band : 1;
  for (int k = 0; &m->act[k] != a; k++) /* one actuator per joint */
    if (m->act[k].hinge == j)
      return fmbi_compile_fail(c, s->line, s->name,
                               "motor '%s': joint '%s' has another actuator ('%s')", s->name,
                               s->hinge, m->act[k].name);
  h->armature = s->gear * s->gear * s->rotor_inertia;
  return FMB_OK;
}

/* A thruster: its body a moving body of the model, its direction non-zero (normalized), its
 * force > 0, period, minimum impulse bit and Isp finite and >= 0. */
static fmb_status compile_thruster(fmbi_compile *c, const fmb_actuator_spec *s, fmbi_actuator *a) {
  int b = fmb_model_find_body(c->m, s->body);
  if (b < 0)
    return fmbi_compile_fail(c, s->line, s->name,
                             "thruster '%s' names body '%s', which is no moving body of the model",
                             s->name, s->body);
  double n = sqrt(v3_dot(s->axis, s->axis));
  if (!(n > 0) || !isfinite(n))
    return fmbi_compile_fail(c, s->line, s->name,
                             "the direction of thruster '%s' must be a finite non-zero vector",
                             s->name);
  if (!(isfinite(s->force) && s->force > 0))
    return fmbi_compile_fail(c, s->line, s->name,
                             "force of thruster '%s' must be finite and > 0, got %g", s->name,
                             s->force);
  fmb_status st;
  if ((st = check_nonneg(c, s, "pwm_period", s->pwm_period)) ||
      (st = check_nonneg(c, s, "min_impulse", s->min_impulse)) ||
      (st = check_nonneg(c, s, "isp", s->isp)))
    return st;
  a->hinge = -1;
  a->body = b;
  a->yoff = -1;
  v3_scale(a->axis, s->axis, 1.0 / n);
  v3_copy(a->pos, s->pos);
  a->force = s->force;
  a->min_on = s->min_impulse / s->force;
  a->period = s->pwm_period;
  a->isp = s->isp;
  return FMB_OK;
}

fmb_status fmbi_compile_actuators(fmbi_compile *c) {
  const fmb_model_spec *s = c->spec;
  fmb_model *m = c->m;
  m->nact = s->n_actuators > 0 && s->actuators ? s->n_actuators : 0;
  fmb_status st = fmbi_compile_alloc(c, FMB_MODEL_ACTS);
  for (int k = 0; st == FMB_OK && k < m->nact; k++) {
    const fmb_actuator_spec *as = &s->actuators[k];
    fmbi_actuator *a = &m->act[k];
    if (!as->name[0] || fmb_model_find_actuator(m, as->name) >= 0)
      return fmbi_compile_fail(c, as->line, as->name,
                               as->name[0] ? "actuator name '%s' is used twice"
                                           : "an actuator needs a name%s",
                               as->name);
    snprintf(a->name, sizeof a->name, "%s", as->name);
    a->type = as->type;
    if (as->type == FMB_ACTUATOR_WHEEL)
      st = compile_wheel(c, as, a);
    else if (as->type == FMB_ACTUATOR_MOTOR)
      st = compile_motor(c, as, a);
    else if (as->type == FMB_ACTUATOR_THRUSTER)
      st = compile_thruster(c, as, a);
    else
      return fmbi_compile_fail(c, as->line, as->name, "actuator '%s': unknown type %d", as->name,
                               (int)as->type);
  }
  return st;
}
