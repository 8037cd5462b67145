/* Restart of a plain run from a row of an earlier run's CSV. The CSV holds every coordinate,
 * rate and work accumulator with 17 significant digits, which read back to the same doubles,
 * and the fixed-step integrators keep no state between steps, so the continued run computes
 * the same rows as the uninterrupted one, bit for bit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/model_internal.h"
#include "flexmb/compare.h"
#include "run/run_internal.h"
#include "util/errors.h"
#include "util/input_file.h"

/* The row of the trace at time t (restart_t_set 0: the last row); -1 if none. */
static long restart_row(const fmb_trace *tr, const fmb_run_options *ro) {
  if (!ro->restart_t_set)
    return tr->nrows - 1;
  for (long i = tr->nrows - 1; i >= 0; i--)
    if (tr->v[i * tr->ncols + tr->tcol] == ro->restart_t)
      return i;
  return -1;
}

/* The state of row i: every position coordinate, every rate, and the two work accumulators
 * (a quaternion hinge's Euler columns are outputs only: its quaternion is read). */
static fmb_status state_from_row(const fmbi_run *r, const fmb_trace *tr, long i, double *state,
                                 fmb_error *err) {
  const fmb_model *m = r->m;
  for (int k = 0; k < m->nstate; k++) {
    const char *name = m->state_name[k]; /* a quaternion hinge: its quat* and omega* columns */
    int c = fmb_trace_find(tr, name);
    if (c < 0)
      return fmb_errorf(err, FMB_ERR_INPUT, tr->path, 1, name,
                        "a restart needs every coordinate, rate, work_input and work_damping "
                        "of the model; this CSV has no column '%s'",
                        name);
    state[k] = tr->v[i * tr->ncols + c];
  }
  return FMB_OK;
}

/* The text of the trace's rows up to row i (its header left out), read into memory before
 * the run's own .partial is opened: the restart may read the .partial it is about to write. */
static fmb_status read_rows_text(fmbi_run_restart *rs, fmb_error *err) {
  const fmb_trace *tr = rs->tr;
  FILE *in = fmb_input_fopen(tr->path, FMB_INPUT_MAX_TRACE, "the restart CSV", err);
  if (!in)
    return err->status;
  long line = 1, last = tr->line[rs->row];
  size_t cap = 1 << 16, n = 0;
  char *text = malloc(cap);
  int ch, header = 1;
  while (text && line <= last && (ch = fgetc(in)) != EOF) {
    if (!header) {
      if (n + 1 >= cap) {
        char *bigger = realloc(text, cap *= 2);
        if (!bigger)
          free(text);
        text = bigger;
        if (!text)
          break;
      }
      text[n++] = (char)ch;
    }
    if (ch == '\n')
      line++, header = 0;
  }
  fclose(in);
  if (!text)
    return fmb_errorf(err, FMB_ERR_NOMEM, tr->path, 0, NULL, "out of memory");
  rs->text = text;
  rs->text_len = n;
  return FMB_OK;
}

/* The earlier run's columns must be this run's. */
static fmb_status same_columns(const fmbi_run *r, const fmb_trace *tr, fmb_error *err) {
  const fmbi_run_output *out = &r->out;
  if (tr->ncols != out->ncols)
    return fmb_errorf(err, FMB_ERR_INPUT, tr->path, 1, "columns",
                      "the CSV has %d columns, this run writes %d: a restart continues the same "
                      "columns",
                      tr->ncols, out->ncols);
  for (int c = 0; c < out->ncols; c++)
    if (strcmp(tr->names[c], out->names[c]))
      return fmb_errorf(err, FMB_ERR_INPUT, tr->path, 1, "columns",
                        "column %d is '%s' in the CSV and '%s' in this run", c + 1, tr->names[c],
                        out->names[c]);
  return FMB_OK;
}

fmb_status fmbi_run_restart_load(fmbi_run *r, const fmb_run_options *ro, fmbi_run_restart *rs,
                                 fmb_error *err) {
  memset(rs, 0, sizeof *rs);
  if (!r->hooks->restartable || FMB_METHOD_IS_SUNDIALS(r->method))
    return fmb_errorf(err, FMB_ERR_INPUT, r->base->file, 0, "restart",
                      "--restart continues plain runs with a fixed-step integrator (gill, rk4); "
                      "this is a %s with %s",
                      r->hooks->what, fmb_method_name(r->method));
  if (!(rs->tr = fmb_trace_load(ro->restart_csv, err)))
    return err->status;
  const fmb_trace *tr = rs->tr;
  long i = rs->row = restart_row(tr, ro);
  if (i < 0)
    return fmb_errorf(err, FMB_ERR_INPUT, tr->path, 0, "t",
                      "no row at t = %.17g (give a time that is in the t column)", ro->restart_t);
  double t = tr->v[i * tr->ncols + tr->tcol];
  long k = lround(t / r->dt);
  if (k < 0 || k >= r->nsteps || (double)k * r->dt != t)
    return fmb_errorf(err, FMB_ERR_INPUT, tr->path, (int)tr->line[i], "t",
                      "t = %.17g is not a step of this run (k dt with dt = %g, before t_final = "
                      "%g): restart with the scenario and dt of the run that wrote the CSV",
                      t, r->dt, r->tf);
  rs->t = t;
  rs->k0 = k;
  fmb_status st = same_columns(r, tr, err);
  if (st == FMB_OK)
    st = state_from_row(r, tr, i, r->d->state, err);
  if (st == FMB_OK)
    st = read_rows_text(rs, err);
  return st;
}

fmb_status fmbi_run_restart_apply(fmbi_run *r, fmbi_run_restart *rs, fmb_error *err) {
  r->d->t = rs->t;
  if (r->out.fp && fwrite(rs->text, 1, rs->text_len, r->out.fp) != rs->text_len)
    return fmb_errorf(err, FMB_ERR_IO, r->rep->out_path, 0, NULL,
                      "error writing the restarted rows");
  if (r->out.fp)
    r->rep->rows += rs->row + 1;
  return FMB_OK;
}

void fmbi_run_restart_free(fmbi_run_restart *rs) {
  fmb_trace_free(rs->tr);
  free(rs->text);
  memset(rs, 0, sizeof *rs);
}
