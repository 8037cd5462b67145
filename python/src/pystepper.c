/* flexmb.Stepper: an integrator by name (fmb_stepper), made for the state size at first use. */
#include "pyflexmb.h"

static int stepper_init(pyfmb_stepper *o, PyObject *args, PyObject *kw) {
  static char *kws[] = {"method", "rtol", "atol", "max_step", "max_steps", NULL};
  const char *name = "gill";
  fmb_stepper_options_default(&o->opt);
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|sdddl:Stepper", kws, &name, &o->opt.rtol,
                                   &o->opt.atol, &o->opt.max_step, &o->opt.max_steps))
    return -1;
  if (!fmb_method_from_name(name, &o->method)) {
    fmb_error err;
    fmb_error_clear(&err);
    err.status = FMB_ERR_INPUT;
    snprintf(err.where, sizeof err.where, "method");
    snprintf(err.msg, sizeof err.msg, "unknown integrator '%s'; valid: %s", name, FMB_METHOD_NAMES);
    pyfmb_raise(&err);
    return -1;
  }
  fmb_stepper_free(o->s);
  o->s = NULL, o->n = 0;
  return 0;
}

fmb_stepper *pyfmb_stepper_for(pyfmb_stepper *o, int n) {
  if (o->busy) {
    PyErr_SetString(PyExc_RuntimeError, "the Stepper is in use by another thread");
    return NULL;
  }
  if (o->s && o->n == n)
    return o->s;
  fmb_stepper_free(o->s);
  fmb_error err;
  fmb_error_clear(&err);
  o->s = fmb_stepper_create_with(o->method, n, &o->opt, &err);
  o->n = o->s ? n : 0;
  if (!o->s)
    pyfmb_raise(&err);
  return o->s;
}

static void stepper_dealloc(pyfmb_stepper *o) {
  fmb_stepper_free(o->s);
  Py_TYPE(o)->tp_free((PyObject *)o);
}

static PyObject *stepper_reset(pyfmb_stepper *o, PyObject *noargs) {
  (void)noargs;
  if (o->s)
    fmb_stepper_reset(o->s);
  Py_RETURN_NONE;
}

/* stats(): the integrator's counters since it was made. */
static PyObject *stepper_stats(pyfmb_stepper *o, PyObject *noargs) {
  (void)noargs;
  fmb_stepper_stats st = {0};
  if (o->s)
    fmb_stepper_get_stats(o->s, &st);
  return Py_BuildValue("{s:l,s:l,s:l,s:l,s:l,s:l,s:l,s:d}", "steps", st.steps, "rhs_evals",
                       st.rhs_evals, "err_test_fails", st.err_test_fails, "nonlin_iters",
                       st.nonlin_iters, "nonlin_fails", st.nonlin_fails, "jac_evals", st.jac_evals,
                       "restarts", st.restarts, "last_step", st.last_step);
}

static PyObject *stepper_method(pyfmb_stepper *o, void *c) {
  (void)c;
  return PyUnicode_FromString(fmb_method_name(o->method));
}

static PyObject *stepper_repr(pyfmb_stepper *o) {
  return PyUnicode_FromFormat("<flexmb.Stepper '%s'>", fmb_method_name(o->method));
}

static PyMethodDef stepper_methods[] = {
    {"reset", (PyCFunction)stepper_reset, METH_NOARGS,
     "forget the step history (adaptive methods)"},
    {"stats", (PyCFunction)stepper_stats, METH_NOARGS, "integrator statistics"},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef stepper_getset[] = {
    {"method", (getter)stepper_method, NULL, "the integrator's name", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

PyTypeObject pyfmb_stepper_type = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "flexmb.Stepper",
    .tp_basicsize = sizeof(pyfmb_stepper),
    .tp_dealloc = (destructor)stepper_dealloc,
    .tp_repr = (reprfunc)stepper_repr,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Stepper(method='gill', rtol=1e-8, atol=1e-10, max_step=0, max_steps=1000000): "
              "gill | rk4 | cvode-bdf | cvode-adams | arkode-erk | arkode-dirk",
    .tp_methods = stepper_methods,
    .tp_getset = stepper_getset,
    .tp_init = (initproc)stepper_init,
    .tp_new = PyType_GenericNew,
};
