/* Forward dynamics f(t, ȳ) of eq. 108-113: the pipeline of §4.1.1 steps (2)-(5) and the
 * solve of eq. 113, plus the power of the inputs and of the damping (for the work-energy
 * balance, integrated as two extra states). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "body_inertia.h"
#include "hinges.h"
#include "stages.h"

static fmb_status numeric_error(fmb_error *err, double t, const char *where, const char *msg) {
  if (err) {
    fmb_error_clear(err);
    err->status = FMB_ERR_NUMERIC;
    err->time = t;
    snprintf(err->where, sizeof err->where, "%s", where);
    snprintf(err->msg, sizeof err->msg, "%s", msg);
  }
  return FMB_ERR_NUMERIC;
}

fmb_status fmb_stage_kinematics(const fmb_model *m, fmb_data *d, const double *y, const double *yd,
                                double t, fmb_error *err) {
  static const double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, zero[6] = {0};
  for (int j = 0; j < m->n; j++) {
    const fmb_body *b = &m->body[j];
    const fmb_hinge *h = &m->hinge[j];
    int p = h->parent;
    fmb_hinge_kin k = {d->A + 9 * j,   d->r + 3 * j,      d->rij + 3 * j,
                       d->V + b->voff, d->U + m->uoff[j], d->beta + b->voff};
    const double *Ai = p >= 0 ? d->A + 9 * p : E;
    const double *ri = p >= 0 ? d->r + 3 * p : zero;
    const double *Vi = p >= 0 ? d->V + m->body[p].voff : zero;
    if (fmb_hinge_kinematics(h, b->dim, Ai, ri, Vi, y, yd, d->opt.euler_cos_min, &k) != 0) {
      char msg[256];
      snprintf(msg, sizeof msg,
               "Euler-angle singularity: |cos beta| = %.3g below %.3g (beta = %.6f rad); the "
               "x-y-z angles of this free hinge cannot represent the attitude here",
               fabs(cos(y[h->yoff + 4])), d->opt.euler_cos_min, y[h->yoff + 4]);
      return numeric_error(err, t, h->name, msg);
    }
  }
  return FMB_OK;
}

void fmb_stage_body_terms(const fmb_model *m, fmb_data *d, const double *y) {
  for (int j = 0; j < m->n; j++) {
    const fmb_body *b = &m->body[j];
    const double *a = y + m->hinge[j].yoff + m->hinge[j].nq;
    fmb_body_moments_t mo;
    mo.Q = d->Qwork;
    fmb_body_moments(b, a, &mo);
    const double *A = d->A + 9 * j;
    double *f = d->f + b->voff;
    fmb_body_mass_matrix(b, A, &mo, d->M + m->moff[j]);
    fmb_body_quadratic(b, A, &mo, d->V + b->voff, f);
    /* f = -w + f^o - f^u (eq. 87, 90, 92) */
    const double *wr = d->wrench + 6 * j;
    for (int r = 0; r < 6; r++)
      f[r] = -f[r] + wr[r];
    const double *da = d->V + b->voff + 6;
    for (int i = 0; i < b->nmodes; i++)
      f[6 + i] =
          -f[6 + i] - (b->omega[i] * b->omega[i] * a[i] + 2.0 * b->zeta[i] * b->omega[i] * da[i]);
  }
}

/* Inputs and their power at the current kinematics. */
static fmb_status eval_inputs(const fmb_model *m, fmb_data *d, double t, const double *state,
                              fmb_error *err) {
  memset(d->tau, 0, sizeof(double) * (size_t)m->ny);
  memset(d->wrench, 0, sizeof(double) * 6 * (size_t)m->n);
  if (d->input) {
    int rc = d->input(t, state, d->tau, d->wrench, d->input_user);
    if (rc != 0)
      return numeric_error(err, t, "inputs", "the input callback reported a failure");
  }
  for (int i = 0; i < m->ny; i++)
    if (!isfinite(d->tau[i]))
      return numeric_error(err, t, m->coord_name[i], "non-finite hinge torque from the inputs");
  for (int i = 0; i < 6 * m->n; i++)
    if (!isfinite(d->wrench[i]))
      return numeric_error(err, t, m->body[i / 6].name, "non-finite external wrench");
  return FMB_OK;
}

static void eval_power(const fmb_model *m, fmb_data *d, const double *yd) {
  double pin = 0, pd = 0;
  for (int j = 0; j < m->n; j++) {
    const fmb_hinge *h = &m->hinge[j];
    const fmb_body *b = &m->body[j];
    if (h->type == FMB_HINGE_REVOLUTE)
      pin += d->tau[h->yoff] * yd[h->yoff];
    const double *V = d->V + b->voff, *wr = d->wrench + 6 * j;
    for (int r = 0; r < 6; r++)
      pin += wr[r] * V[r];
    for (int i = 0; i < b->nmodes; i++)
      pd += 2.0 * b->zeta[i] * b->omega[i] * V[6 + i] * V[6 + i];
  }
  d->power_in = pin;
  d->power_damp = pd;
}

fmb_status fmb_forward(const fmb_model *m, fmb_data *d, double t, const double *state,
                       double *dstate, fmb_error *err) {
  int ny = m->ny;
  const double *y = state, *yd = state + ny;
  for (int i = 0; i < 2 * ny; i++)
    if (!isfinite(state[i])) {
      char msg[160];
      snprintf(msg, sizeof msg, "non-finite state: %s%s = %g", i < ny ? "" : "d",
               m->coord_name[i % ny], state[i]);
      return numeric_error(err, t, m->coord_name[i % ny], msg);
    }
  fmb_status st = fmb_stage_kinematics(m, d, y, yd, t, err);
  if (st != FMB_OK)
    return st;
  if ((st = eval_inputs(m, d, t, state, err)) != FMB_OK)
    return st;
  fmb_stage_body_terms(m, d, y);
  fmb_stage_assemble(m, d);
  /* eq. 113: Z ÿ = z̄ */
  if (d->opt.solver == FMB_SOLVER_CHOLESKY)
    st = fmb_solve_cholesky(ny, d->Z, d->zbar, d->ydd, d->solve_work);
  else
    st = fmb_solve_gauss(ny, d->Z, d->zbar, d->ydd, d->opt.refine_eps, d->opt.refine_max_iter,
                         d->solve_work, d->solve_iwork, &d->solver_iters);
  if (st != FMB_OK)
    return numeric_error(err, t, "Z",
                         d->opt.solver == FMB_SOLVER_CHOLESKY
                             ? "Z is not positive definite (Cholesky failed)"
                             : "Z is singular or iterative refinement did not converge "
                               "(complete-pivot Gauss, §4.1.2)");
  for (int i = 0; i < ny; i++)
    if (!isfinite(d->ydd[i]))
      return numeric_error(err, t, m->coord_name[i], "non-finite generalized acceleration");
  eval_power(m, d, yd);
  memcpy(dstate, yd, sizeof(double) * (size_t)ny);
  memcpy(dstate + ny, d->ydd, sizeof(double) * (size_t)ny);
  dstate[2 * ny] = d->power_in;
  dstate[2 * ny + 1] = d->power_damp;
  return FMB_OK;
}
