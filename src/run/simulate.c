/* Batch run of a scenario (§4.1.1 steps (1)-(10)): fixed-step integration from t = 0 to
 * t_final with CSV output. The CSV is written under a ".partial" name and renamed only when
 * the run completes, so a failed run never leaves a file that looks like a finished result. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/number_format.h"
#include "flexmb/run.h"
#include "engine/model_internal.h"
#include "util/errors.h"
#include "util/clock.h"
#include "run/columns.h"
#include "run/run_options.h"
#include "integrate/sundials.h"

typedef struct {
  int kind;
  int idx;
} colspec;

void fmb_run_options_default(fmb_run_options *o) {
  memset(o, 0, sizeof *o);
}

/* Enumerate columns (names may be NULL to count). kinds/idx filled when spec != NULL. */
static int enumerate(const fmb_model *m, char (*names)[FMB_NAME_MAX], colspec *spec, int max) {
  int c = 0;
#define ADD(kind_, idx_, ...)                                                                      \
  do {                                                                                             \
    if (c < max) {                                                                                 \
      if (names)                                                                                   \
        snprintf(names[c], FMB_NAME_MAX, __VA_ARGS__);                                             \
      if (spec)                                                                                    \
        spec[c].kind = kind_, spec[c].idx = idx_;                                                  \
    }                                                                                              \
    c++;                                                                                           \
  } while (0)
  static const char *xyz[3] = {"x", "y", "z"};
  static const char *eul[3] = {"alpha", "beta", "gamma"};
  ADD(FMB_COL_T, 0, "t");
  for (int i = 0; i < m->ny; i++)
    ADD(FMB_COL_Y, i, "%s", m->coord_name[i]);
  for (int i = 0; i < m->ny; i++)
    ADD(FMB_COL_YD, i, "d%.*s", FMB_NAME_MAX - 2, m->coord_name[i]);
  for (int k = 0; k < 3; k++)
    ADD(FMB_COL_P, k, "momentum_%s", xyz[k]);
  for (int k = 0; k < 3; k++)
    ADD(FMB_COL_L, k, "angmom_%s", xyz[k]);
  ADD(FMB_COL_EK, 0, "energy_kinetic");
  ADD(FMB_COL_EE, 0, "energy_elastic");
  ADD(FMB_COL_ET, 0, "energy_total");
  ADD(FMB_COL_WI, 0, "work_input");
  ADD(FMB_COL_WD, 0, "work_damping");
  if (m->has_ee) {
    for (int k = 0; k < 3; k++)
      ADD(FMB_COL_EEP, k, "ee_%s", xyz[k]);
    for (int k = 0; k < 3; k++)
      ADD(FMB_COL_EEP, 3 + k, "ee_%s", eul[k]);
  }
  for (int b = 0; b < m->n; b++)
    if (m->body[b].has_tip) {
      char tip[FMB_NAME_MAX];
      fmb_tip_column_name(m, b, tip, sizeof tip);
      ADD(FMB_COL_TIP, b, "%s", tip);
    }
  for (int j = 0; j < m->n; j++)
    if (m->hinge[j].type == FMB_HINGE_REVOLUTE)
      ADD(FMB_COL_TAU, m->hinge[j].yoff, "tau_%.*s", FMB_NAME_MAX - 6,
          m->coord_name[m->hinge[j].yoff]);
#undef ADD
  return c;
}

int fmb_csv_columns(const fmb_model *m, char (*names)[FMB_NAME_MAX], int max) {
  return enumerate(m, names, NULL, max);
}

/* One CSV row at the state in d, whose outputs o the caller has just evaluated. */
static fmb_status write_row(FILE *fp, const fmb_model *m, fmb_data *d, const colspec *cols,
                            int ncols, const fmb_outputs *o) {
  int need_tau = 0;
  for (int c = 0; c < ncols; c++)
    need_tau |= cols[c].kind == FMB_COL_TAU;
  if (need_tau) {
    memset(d->tau, 0, sizeof(double) * (size_t)m->ny);
    memset(d->wrench, 0, sizeof(double) * 6 * (size_t)m->n);
    if (d->input)
      d->input(d->t, d->state, d->tau, d->wrench, d->input_user);
  }
  fmb_csv_row row;
  fmb_csv_row_begin(&row, fp);
  for (int c = 0; c < ncols; c++)
    fmb_csv_row_put(&row, cols[c].kind == FMB_COL_TAU
                              ? d->tau[cols[c].idx]
                              : fmb_column_value(m, d, o, cols[c].kind, cols[c].idx));
  fmb_csv_row_end(&row);
  return ferror(fp) ? FMB_ERR_IO : FMB_OK;
}

/* LAPACK: generalized symmetric-definite eigenproblem A x = lambda B x */
void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a,
            const int *lda, double *b, const int *ldb, double *w, double *work, const int *lwork,
            int *info);

/* Highest vibration frequency of the coupled system linearized at the initial state:
 * K x = omega^2 Z x with Z the mass matrix of eq. 113 and K the modal stiffness diag(omega_k^2)
 * on the modal coordinates. On a free-floating base the wing vibrates against the rest of the
 * system, so this is higher than the highest cantilever frequency (25 % higher for 5 modes
 * per wing, docs/verification.md): the stability guard must use it. 0 without modes. */
static fmb_status coupled_omega_max(const fmb_model *m, fmb_data *d, const double *state0,
                                    double *wmax, fmb_error *err) {
  int ny = m->ny, nmodes = 0;
  *wmax = 0;
  for (int b = 0; b < m->n; b++)
    nmodes += m->body[b].nmodes;
  if (nmodes == 0)
    return FMB_OK;
  size_t nn = (size_t)ny * (size_t)ny;
  double *K = calloc(2 * nn + (size_t)ny, sizeof(double));
  if (!K)
    return fmb_errorf(err, FMB_ERR_NOMEM, "", 0, "", "out of memory");
  double *Z = K + nn, *lam = Z + nn;
  fmb_status st = fmb_mass_matrix_eval(m, d, 0.0, state0, err);
  if (st == FMB_OK) {
    memcpy(Z, fmb_data_Z(d), sizeof(double) * nn);
    for (int b = 0; b < m->n; b++) {
      int a0 = m->hinge[b].yoff + fmb_model_hinge_ny(m, b) - m->body[b].nmodes;
      for (int k = 0; k < m->body[b].nmodes; k++)
        K[(size_t)(a0 + k) * (size_t)ny + (size_t)(a0 + k)] =
            m->body[b].omega[k] * m->body[b].omega[k];
    }
    int itype = 1, info = 0, lwork = -1;
    double wq;
    dsygv_(&itype, "N", "U", &ny, K, &ny, Z, &ny, lam, &wq, &lwork, &info);
    lwork = (int)wq;
    double *work = info == 0 ? malloc(sizeof(double) * (size_t)(lwork > 1 ? lwork : 1)) : NULL;
    if (work)
      dsygv_(&itype, "N", "U", &ny, K, &ny, Z, &ny, lam, work, &lwork, &info);
    if (work && info == 0)
      *wmax = sqrt(fmax(lam[ny - 1], 0.0));
    free(work);
  }
  free(K);
  return st;
}

static double norm3(const double *v) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

fmb_status fmb_run_scenario(const fmb_scenario *sc, const fmb_run_options *ro, const char *csv_path,
                            fmb_run_report *rep, fmb_error *err) {
  const fmb_model *m = sc->model;
  fmb_run_report dummy;
  if (!rep)
    rep = &dummy;
  memset(rep, 0, sizeof *rep);
  fmb_error_clear(err);
  double dt = ro && ro->dt_set ? ro->dt : sc->dt;
  double tf = ro && ro->t_final_set ? ro->t_final : sc->t_final;
  int every = ro && ro->output_every_set ? ro->output_every : sc->output_every;
  fmb_options opt = fmb_run_path(&sc->options, ro);
  fmb_method method = ro && ro->method_set ? ro->method : sc->method;
  double rtol = ro && ro->rtol_set ? ro->rtol : sc->rtol;
  double atol = ro && ro->atol_set ? ro->atol : sc->atol;
  int adaptive = FMB_METHOD_IS_SUNDIALS(method);
  rep->method = method;
  char msg[1400];
  if (!(dt > 0) || !isfinite(dt) || !(tf > 0) || !isfinite(tf) || every < 1)
    return fmb_errorf(err, FMB_ERR_INPUT, sc->file, 0, "dt",
                      "dt and t_final must be finite and > 0, output_every >= 1");
  /* Stability guard for the stiffest mode: explicit RK4/Gill is stable for
   * |lambda| dt below about 2.8 on the imaginary axis. (The adaptive SUNDIALS methods
   * choose their own steps; dt is only their output interval.) */
  for (int b = 0; b < m->n && !adaptive; b++)
    for (int k = 0; k < m->body[b].nmodes; k++) {
      double w = m->body[b].omega[k];
      if (w * dt > opt.max_omega_dt) {
        snprintf(msg, sizeof msg,
                 "dt = %g s is too large for mode %d of %s (%.4g Hz): omega*dt = %.3g exceeds "
                 "%.3g, where the explicit integrator goes unstable; use dt <= %.3g s or fewer "
                 "modes",
                 dt, k + 1, m->body[b].name, w / (2 * M_PI), w * dt, opt.max_omega_dt,
                 opt.max_omega_dt / w);
        return fmb_errorf(err, FMB_ERR_INPUT, sc->file, 0, m->body[b].name, "%s", msg);
      }
    }
  int nall = enumerate(m, NULL, NULL, 0);
  colspec allc[1024];
  char(*alln)[FMB_NAME_MAX] = NULL;
  if (nall > 1024)
    return fmb_errorf(err, FMB_ERR_INPUT, sc->file, 0, "columns", "too many columns");
  char names[1024][FMB_NAME_MAX];
  alln = names;
  enumerate(m, alln, allc, nall);
  colspec cols[1024];
  int ncols = 0;
  if (sc->n_columns > 0) {
    for (int c = 0; c < sc->n_columns && c < 1024; c++) {
      int found = -1;
      for (int k = 0; k < nall; k++)
        if (strcmp(alln[k], sc->columns[c]) == 0)
          found = k;
      if (found < 0) {
        snprintf(msg, sizeof msg, "unknown output column '%s' (see flexmb run --help)",
                 sc->columns[c]);
        return fmb_errorf(err, FMB_ERR_INPUT, sc->file, 0, "columns", "%s", msg);
      }
      cols[ncols++] = allc[found];
    }
  } else {
    memcpy(cols, allc, sizeof(colspec) * (size_t)nall);
    ncols = nall;
  }
  fmb_data *d = fmb_data_create(m, &opt, err);
  if (!d)
    return err->status;
  memcpy(d->state, sc->state0, sizeof(double) * (size_t)m->nstate);
  d->t = 0;
  fmb_data_set_input(d, fmb_scenario_inputs, (void *)sc);
  if (!adaptive && m->omega_max > 0) {
    /* the same guard on the coupled system's highest frequency (see coupled_omega_max) */
    double wc;
    fmb_status gst = coupled_omega_max(m, d, sc->state0, &wc, err);
    if (gst == FMB_OK && wc * dt > opt.max_omega_dt) {
      snprintf(msg, sizeof msg,
               "dt = %g s is too large for the highest vibration of the coupled system (%.4g Hz "
               "at the initial state; the highest cantilever mode is %.4g Hz): omega*dt = %.3g "
               "exceeds %.3g, where the explicit integrator goes unstable; use dt <= %.3g s or "
               "fewer modes",
               dt, wc / (2 * M_PI), m->omega_max / (2 * M_PI), wc * dt, opt.max_omega_dt,
               opt.max_omega_dt / wc);
      gst = fmb_errorf(err, FMB_ERR_INPUT, sc->file, 0, "dt", "%s", msg);
    }
    if (gst != FMB_OK) {
      fmb_data_free(d);
      return gst;
    }
  }
  fmb_stepper *stp = NULL;
  fmb_sun *sun = NULL;
  if (adaptive) {
    sun = fmb_sun_create(method, m, d, rtol, atol, tf, err);
    if (!sun) {
      fmb_data_free(d);
      if (!err->file[0])
        fmb_copy_bounded(err->file, sizeof err->file, sc->file);
      return err->status;
    }
  } else if (!(stp = fmb_stepper_create(method, m->nstate))) {
    fmb_data_free(d);
    return fmb_errorf(err, FMB_ERR_NOMEM, "", 0, "", "cannot create the integrator");
  }
  FILE *fp = NULL;
  if (csv_path) {
    snprintf(rep->out_path, sizeof rep->out_path, "%s.partial", csv_path);
    fp = fopen(rep->out_path, "w");
    if (!fp) {
      fmb_stepper_free(stp);
      fmb_sun_free(sun);
      fmb_data_free(d);
      snprintf(msg, sizeof msg, "cannot open '%s' for writing", rep->out_path);
      return fmb_errorf(err, FMB_ERR_IO, rep->out_path, 0, "", "%s", msg);
    }
    for (int c = 0; c < ncols; c++) {
      int k = 0;
      for (; k < nall; k++)
        if (allc[k].kind == cols[c].kind && allc[k].idx == cols[c].idx)
          break;
      fprintf(fp, c ? ",%s" : "%s", alln[k]);
    }
    fputc('\n', fp);
  }
  long nsteps = (long)ceil(tf / dt - 1e-9);
  rep->dt = dt;
  double t0 = fmb_now_s();
  fmb_outputs o0 = {0}, o = {0};
  fmb_status st = fmb_outputs_eval(m, d, &o0, err);
  double pref = 0, lref = 0;
  if (st == FMB_OK) {
    /* reference magnitudes: the initial momenta, or the scale the inputs generate */
    pref = norm3(o0.momentum);
    lref = norm3(o0.angmom);
    if (fp)
      st = write_row(fp, m, d, cols, ncols, &o0);
    if (fp && st == FMB_OK)
      rep->rows++;
  }
  double pmax = 0, lmax = 0, dp = 0, dl = 0;
  for (long k = 0; k < nsteps && st == FMB_OK; k++) {
    double t_next = (k + 1 == nsteps) ? tf : (double)(k + 1) * dt;
    double h = t_next - d->t;
    /* Gill/RK4: one step of h; SUNDIALS: adaptive steps to t_next, dense output there */
    st = sun ? fmb_sun_advance(sun, t_next, err) : fmb_step(m, d, stp, h, err);
    if (st != FMB_OK)
      break;
    d->t = t_next;
    rep->steps++;
    int out_now = ((k + 1) % every == 0) || (k + 1 == nsteps);
    if (!out_now)
      continue; /* outputs (and the drift figures) are sampled at the output rows only */
    st = fmb_outputs_eval(m, d, &o, err);
    if (st != FMB_OK)
      break;
    for (int r = 0; r < 3; r++) {
      double a = fabs(o.momentum[r] - o0.momentum[r]), b = fabs(o.angmom[r] - o0.angmom[r]);
      if (a > dp)
        dp = a;
      if (b > dl)
        dl = b;
    }
    if (o.momentum_scale > pmax)
      pmax = o.momentum_scale;
    if (o.angmom_scale > lmax)
      lmax = o.angmom_scale;
    if (fp && out_now) {
      st = write_row(fp, m, d, cols, ncols, &o);
      if (st != FMB_OK)
        break;
      rep->rows++;
    }
  }
  rep->wall_s = fmb_now_s() - t0;
  rep->t_end = d->t;
  if (sun) {
    fmb_sun_stats ss;
    fmb_sun_get_stats(sun, &ss);
    rep->steps = ss.steps;
    rep->rhs_evals = ss.rhs_evals;
    rep->err_test_fails = ss.err_test_fails;
    rep->nonlin_iters = ss.nonlin_iters;
    rep->nonlin_fails = ss.nonlin_fails;
    rep->jac_evals = ss.jac_evals;
    rep->last_step = ss.last_h;
  } else {
    rep->rhs_evals = 4 * rep->steps;
    rep->last_step = dt;
  }
  {
    /* momentum of a free-floating system driven by internal torques stays at its initial
     * value; the drift is relative to the largest sum over bodies of |p_j| (|L_j|) seen,
     * the natural scale when the total is zero. */
    double ps = fmax(fmax(pref, pmax), 1e-300), ls = fmax(fmax(lref, lmax), 1e-300);
    rep->momentum_drift = dp / ps;
    rep->angmom_drift = dl / ls;
  }
  if (fp) {
    if (fclose(fp) != 0 && st == FMB_OK)
      st = fmb_errorf(err, FMB_ERR_IO, rep->out_path, 0, "", "error writing the CSV file");
  }
  if (st == FMB_OK) {
    rep->completed = 1;
    if (csv_path) {
      if (rename(rep->out_path, csv_path) != 0) {
        snprintf(msg, sizeof msg, "cannot rename '%s' to '%s'", rep->out_path, csv_path);
        st = fmb_errorf(err, FMB_ERR_IO, csv_path, 0, "", "%s", msg);
      } else {
        snprintf(rep->out_path, sizeof rep->out_path, "%s", csv_path);
      }
    }
  } else if (csv_path) {
    size_t len = strlen(err->msg);
    snprintf(err->msg + len, sizeof err->msg - len,
             "; run stopped at t = %.6g s of %g s, the %ld rows computed are kept in '%s'", d->t,
             tf, rep->rows, rep->out_path);
  }
  fmb_stepper_free(stp);
  fmb_sun_free(sun);
  fmb_data_free(d);
  return st;
}
