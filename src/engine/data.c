/* fmb_data: the time-varying state, the inputs and every workspace buffer, allocated once
 * (MuJoCo's mjData). Nothing is allocated after fmb_data_create. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/hinges.h"
#include "engine/model_internal.h"

void fmb_options_default(fmb_options *opt) {
  opt->solver = FMB_SOLVER_GAUSS;
  opt->assembly = FMB_ASSEMBLY_ARTICULATED;
  opt->refine_eps = 1e-12;
  opt->refine_max_iter = 20;
  opt->euler_cos_min = 1e-3;
  opt->max_omega_dt = 2.5;
}

void fmb_data_free(fmb_data *d) {
  if (!d)
    return;
  free(d->state);
  free(d->A);
  free(d->r);
  free(d->rij);
  free(d->V);
  free(d->beta);
  free(d->U);
  free(d->M);
  free(d->f);
  free(d->Qwork);
  free(d->hk);
  free(d->ghat);
  free(d->G);
  free(d->fstar);
  free(d->H);
  free(d->Kc);
  free(d->Fc);
  free(d->U0);
  free(d->mcol);
  free(d->W0);
  free(d->Kd);
  free(d->Ia);
  free(d->pa);
  free(d->IaU);
  free(d->Dfac);
  free(d->dfoff);
  free(d->uj);
  free(d->Irw);
  free(d->Vd);
  free(d->abaw);
  free(d->Z);
  free(d->zbar);
  free(d->tau);
  free(d->wrench);
  free(d->ydd);
  free(d->solve_work);
  free(d->solve_iwork);
  free(d->scratch_state);
  free(d->presc);
  free(d->lambda);
  free(d->Zr);
  free(d->zr);
  free(d->xr);
  free(d->ridx);
  free(d);
}

static double *dalloc(size_t n) {
  return calloc(n > 0 ? n : 1, sizeof(double));
}

fmb_data *fmb_data_create(const fmb_model *m, const fmb_options *opt, fmb_error *err) {
  fmb_data *d = calloc(1, sizeof *d);
  if (!d)
    goto nomem;
  d->m = m;
  if (opt)
    d->opt = *opt;
  else
    fmb_options_default(&d->opt);
  size_t n = (size_t)m->n, ny = (size_t)m->ny, nv = (size_t)m->nvel;
  d->state = dalloc((size_t)m->nstate);
  d->A = dalloc(9 * n);
  d->r = dalloc(3 * n);
  d->rij = dalloc(3 * n);
  d->V = dalloc(nv);
  d->beta = dalloc(nv);
  d->U = dalloc((size_t)m->usize);
  d->M = dalloc((size_t)m->msize);
  d->f = dalloc(nv);
  d->Qwork = dalloc(9 * (size_t)m->smax);
  d->hk = calloc((size_t)m->n, sizeof *d->hk);
  d->ghat = dalloc(nv);
  d->G = dalloc((size_t)m->gsize);
  d->fstar = dalloc(nv);
  d->H = dalloc((size_t)m->dmax * ny);
  d->Kc = dalloc((size_t)m->msize > 13 * n ? (size_t)m->msize : 13 * n);
  d->Fc = dalloc(nv);
  d->U0 = dalloc(6 * ny);
  d->mcol = dalloc((size_t)m->mcsize);
  d->W0 = dalloc((size_t)m->wsize);
  d->Kd = dalloc((size_t)m->msize);
  d->Ia = dalloc((size_t)m->msize);
  d->pa = dalloc(nv);
  d->IaU = dalloc((size_t)m->usize);
  d->dfoff = calloc(n + 1, sizeof(int));
  {
    size_t dsz = 0;
    for (int j = 0; d->dfoff && j < m->n; j++) {
      d->dfoff[j] = (int)dsz;
      dsz += (size_t)m->hinge[j].ny * (size_t)m->hinge[j].ny;
    }
    d->Dfac = dalloc(dsz);
  }
  d->uj = dalloc(ny);
  d->Irw = dalloc((size_t)m->dmax * (size_t)m->dmax);
  d->Vd = dalloc(nv);
  {
    int nymax = 1;
    for (int j = 0; j < m->n; j++)
      if (m->hinge[j].ny > nymax)
        nymax = m->hinge[j].ny;
    d->abaw = dalloc(7 * (size_t)nymax);
  }
  d->Z = dalloc(ny * ny);
  d->zbar = dalloc(ny);
  d->tau = dalloc(ny);
  d->wrench = dalloc(6 * n);
  d->ydd = dalloc(ny);
  d->solve_work = dalloc(ny * ny + 4 * ny);
  d->solve_iwork = calloc(2 * ny + 1, sizeof(int));
  d->scratch_state = dalloc(2 * (size_t)m->nstate);
  d->presc = calloc(ny + 1, 1);
  d->lambda = dalloc(ny);
  d->Zr = dalloc(ny * ny);
  d->zr = dalloc(ny);
  d->xr = dalloc(ny);
  d->ridx = calloc(ny + 1, sizeof(int));
  if (!d->state || !d->A || !d->r || !d->rij || !d->V || !d->beta || !d->U || !d->M || !d->f ||
      !d->Qwork || !d->hk || !d->ghat || !d->G || !d->fstar || !d->H || !d->Kc || !d->Fc ||
      !d->U0 || !d->mcol || !d->W0 || !d->Kd || !d->Ia || !d->pa || !d->IaU || !d->dfoff ||
      !d->Dfac || !d->uj || !d->Irw || !d->Vd || !d->abaw || !d->Z || !d->zbar || !d->tau ||
      !d->wrench || !d->ydd || !d->solve_work || !d->solve_iwork || !d->scratch_state)
    goto nomem;
  for (int j = 0; j < m->n; j++)
    fmb_hinge_kin_bind(m, d, j, &d->hk[j]);
  return d;
nomem:
  fmb_data_free(d);
  if (err) {
    fmb_error_clear(err);
    err->status = FMB_ERR_NOMEM;
    strcpy(err->msg, "out of memory allocating the data object");
  }
  return NULL;
}

void fmb_data_set_options(fmb_data *d, const fmb_options *opt) {
  d->opt = *opt;
}
double *fmb_data_state(fmb_data *d) {
  return d->state;
}
const double *fmb_data_state_const(const fmb_data *d) {
  return d->state;
}
double fmb_data_time(const fmb_data *d) {
  return d->t;
}
void fmb_data_set_time(fmb_data *d, double t) {
  d->t = t;
}
void fmb_data_set_input(fmb_data *d, fmb_input_fn fn, void *user) {
  d->input = fn;
  d->input_user = user;
}
const double *fmb_data_Z(const fmb_data *d) {
  return d->Z;
}
const double *fmb_data_zbar(const fmb_data *d) {
  return d->zbar;
}
int fmb_data_solver_iterations(const fmb_data *d) {
  return d->solver_iters;
}
void fmb_data_body_pose(const fmb_data *d, int b, double pos[3], double A[9]) {
  memcpy(pos, d->r + 3 * b, 3 * sizeof(double));
  memcpy(A, d->A + 9 * b, 9 * sizeof(double));
}

fmb_status fmb_data_set_prescribed(fmb_data *d, int iy, int on) {
  if (iy < 0 || iy >= d->m->ny)
    return FMB_ERR_INPUT;
  if (!d->presc[iy] != !on)
    d->npresc += on ? 1 : -1;
  d->presc[iy] = on ? 1 : 0;
  return FMB_OK;
}
int fmb_data_is_prescribed(const fmb_data *d, int iy) {
  return iy >= 0 && iy < d->m->ny && d->presc[iy];
}
void fmb_data_set_prescribe_fn(fmb_data *d, fmb_prescribe_fn fn, void *user) {
  d->presc_fn = fn;
  d->presc_user = user;
}
const double *fmb_data_constraint_forces(const fmb_data *d) {
  return d->lambda;
}
const double *fmb_data_applied_forces(const fmb_data *d) {
  return d->tau;
}
