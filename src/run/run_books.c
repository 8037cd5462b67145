/* Momentum and work-energy bookkeeping of a run. A free-floating system driven by internal
 * torques keeps its momentum p and angular momentum L; every system keeps its work-energy
 * balance E_kin + E_el - W_in + W_damp (the work of the inputs, the energy the modal damping
 * took out, and what impulsive events took out). The drifts are relative to the natural
 * scale of each quantity: the largest sum over bodies of |p_j| (|r_j x p_j| + |h_j|) or of
 * the energy terms seen, which stays meaningful when the total is zero. */
#include <math.h>
#include <string.h>

#include "run/run_internal.h"

static double norm3(const double *v) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static double balance(const fmbi_run_books *b, const fmb_outputs *o) {
  return o->energy_kinetic + o->energy_elastic - o->work_input + o->work_damping + b->lost;
}

void fmbi_run_books_init(fmbi_run_books *b) {
  memset(b, 0, sizeof *b);
}

void fmbi_run_books_add(fmbi_run_books *b, const fmb_outputs *o, double t) {
  if (b->n++ == 0) {
    memcpy(b->p0, o->momentum, sizeof b->p0);
    memcpy(b->L0, o->angmom, sizeof b->L0);
    b->e0 = balance(b, o);
    b->pref = norm3(o->momentum);
    b->lref = norm3(o->angmom);
  }
  for (int r = 0; r < 3; r++) {
    double ep = fabs(o->momentum[r] - b->p0[r]), el = fabs(o->angmom[r] - b->L0[r]);
    if (ep > b->dp)
      b->dp = ep, b->t_dp = t;
    if (el > b->dl)
      b->dl = el, b->t_dl = t;
  }
  double ee = fabs(balance(b, o) - b->e0);
  if (ee > b->de)
    b->de = ee, b->t_de = t;
  b->pscale = fmax(b->pscale, o->momentum_scale);
  b->lscale = fmax(b->lscale, o->angmom_scale);
  b->escale = fmax(b->escale, o->energy_kinetic + fabs(o->energy_elastic) + fabs(o->work_input) +
                                  fabs(o->work_damping));
}

void fmbi_run_books_current(const fmbi_run_books *b, double *de, double *dp, double *dl) {
  *dp = b->dp / fmax(fmax(b->pref, b->pscale), 1e-300);
  *dl = b->dl / fmax(fmax(b->lref, b->lscale), 1e-300);
  *de = b->de / fmax(b->escale, 1e-300);
}

void fmbi_run_books_report(const fmbi_run_books *b, fmb_run_report *rep) {
  fmbi_run_books_current(b, &rep->energy_drift, &rep->momentum_drift, &rep->angmom_drift);
  rep->health.energy_drift = rep->energy_drift;
  rep->health.momentum_drift = rep->momentum_drift;
  rep->health.angmom_drift = rep->angmom_drift;
  rep->health.samples = b->n;
}
