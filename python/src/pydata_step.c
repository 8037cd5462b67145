/* flexmb.Data: steps and advances. Without a Python input callback the GIL is released while
 * the library integrates (another thread's Data steps meanwhile); with one it is kept, since
 * the callback needs it at every right-hand-side evaluation. A Data and a Stepper busy in one
 * thread refuse another (RuntimeError), so that no two threads write one fmb_data. */
#include "pyflexmb.h"

/* Claim d and s for a step (0), or raise (-1). */
static int claim(pyfmb_data *o, pyfmb_stepper *s) {
  if (o->busy || s->busy) {
    PyErr_SetString(PyExc_RuntimeError, o->busy ? "the Data is in use by another thread"
                                                : "the Stepper is in use by another thread");
    return -1;
  }
  o->busy = s->busy = 1;
  return 0;
}

/* n steps of h (n > 0) or one advance to t_out (n == 0). */
static fmb_status integrate(pyfmb_data *o, fmb_stepper *st, double h, long n, double t_out,
                            fmb_error *err) {
  const fmb_model *m = o->model->m;
  fmb_status s = FMB_OK;
  if (n == 0)
    return fmb_advance(m, o->d, st, t_out, err);
  for (long k = 0; k < n && s == FMB_OK; k++)
    s = fmb_step(m, o->d, st, h, err);
  return s;
}

static PyObject *run_steps(pyfmb_data *o, pyfmb_stepper *sp, double h, long n, double t_out) {
  fmb_stepper *st = pyfmb_stepper_for(sp, fmb_model_nstate(o->model->m));
  if (!st || claim(o, sp) < 0)
    return NULL;
  fmb_error err;
  fmb_status s;
  if (o->input_fn) {
    s = integrate(o, st, h, n, t_out, &err);
  } else {
    PyThreadState *ts = PyEval_SaveThread();
    s = integrate(o, st, h, n, t_out, &err);
    PyEval_RestoreThread(ts);
  }
  o->busy = sp->busy = 0;
  if (s != FMB_OK)
    return o->cb_exc ? pyfmb_raise_chained(&err, &o->cb_exc, &o->cb_val, &o->cb_tb)
                     : pyfmb_raise(&err);
  Py_RETURN_NONE;
}

PyObject *pyfmb_data_step(pyfmb_data *o, PyObject *args, PyObject *kw) {
  static char *kws[] = {"stepper", "dt", "n", NULL};
  PyObject *sp;
  double h;
  long n = 1;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "O!d|l:step", kws, &pyfmb_stepper_type, &sp, &h, &n))
    return NULL;
  if (n < 1)
    return PyErr_Format(PyExc_ValueError, "step: n must be >= 1, not %ld", n);
  return run_steps(o, (pyfmb_stepper *)sp, h, n, 0.0);
}

PyObject *pyfmb_data_advance(pyfmb_data *o, PyObject *args) {
  PyObject *sp;
  double t_out;
  if (!PyArg_ParseTuple(args, "O!d:advance", &pyfmb_stepper_type, &sp, &t_out))
    return NULL;
  return run_steps(o, (pyfmb_stepper *)sp, 0.0, 0, t_out);
}
