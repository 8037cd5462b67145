/* flexmb.Scenario: a scenario file loaded (its model, initial state, step, integrator and
 * inputs), for driving its run step by step from Python: scenario.data() and
 * scenario.stepper() are what `flexmb run` integrates. */
#include "pyflexmb.h"

static int scenario_init(pyfmb_scenario *o, PyObject *args, PyObject *kw) {
  static char *kws[] = {"path", "overrides", NULL};
  const char *path;
  PyObject *ov = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "s|O:Scenario", kws, &path, &ov))
    return -1;
  fmb_error err;
  fmb_overrides *o2 = fmb_overrides_new();
  PyObject *seq = ov && ov != Py_None ? PySequence_Fast(ov, "overrides: a list of strings") : NULL;
  fmb_status st = o2 ? FMB_OK : FMB_ERR_NOMEM;
  fmb_error_clear(&err);
  err.status = st;
  for (Py_ssize_t i = 0; seq && st == FMB_OK && i < PySequence_Fast_GET_SIZE(seq); i++) {
    const char *s = PyUnicode_AsUTF8(PySequence_Fast_GET_ITEM(seq, i));
    st = s ? fmb_overrides_add(o2, s, &err) : FMB_ERR_INPUT;
  }
  Py_XDECREF(seq);
  if (PyErr_Occurred() || (ov && ov != Py_None && !seq)) {
    fmb_overrides_free(o2);
    return -1;
  }
  if (st == FMB_OK) {
    fmb_load_options lo;
    fmb_load_options_default(&lo);
    lo.overrides = o2;
    o->sc = fmb_scenario_load_opts(path, &lo, &err);
    st = o->sc ? fmb_overrides_check_used(o2, &err) : err.status;
    if (st != FMB_OK)
      fmb_overrides_locate(o2, &err);
  }
  fmb_overrides_free(o2);
  if (st != FMB_OK) {
    pyfmb_raise(&err);
    return -1;
  }
  return 0;
}

/* A Model wrapping the scenario's model refers to the scenario (which frees both when the last
 * such wrapper is gone); the scenario keeps none, so that no cycle forms. */
static void scenario_dealloc(pyfmb_scenario *o) {
  fmb_scenario_free(o->sc);
  Py_TYPE(o)->tp_free((PyObject *)o);
}

static PyObject *scenario_model(pyfmb_scenario *o, void *c) {
  (void)c;
  return pyfmb_model_wrap(o->sc->model, (PyObject *)o);
}

static PyObject *scenario_get(pyfmb_scenario *o, void *c) {
  const fmb_scenario *sc = o->sc;
  const char *what = c;
  if (!strcmp(what, "dt"))
    return PyFloat_FromDouble(sc->dt);
  if (!strcmp(what, "t_final"))
    return PyFloat_FromDouble(sc->t_final);
  if (!strcmp(what, "output_every"))
    return PyLong_FromLong(sc->output_every);
  if (!strcmp(what, "method"))
    return PyUnicode_FromString(fmb_method_name(sc->method));
  if (!strcmp(what, "file"))
    return PyUnicode_FromString(sc->file);
  if (!strcmp(what, "has_mission"))
    return PyBool_FromLong(sc->mission_line > 0);
  return pyfmb_array_copy(sc->state0, fmb_model_nstate(sc->model)); /* state0 */
}

/* data(): a Data with the scenario's options, initial state and inputs. */
static PyObject *scenario_data(pyfmb_scenario *o, PyObject *noargs) {
  (void)noargs;
  PyObject *model = pyfmb_model_wrap(o->sc->model, (PyObject *)o);
  PyObject *d = model ? pyfmb_data_new_for((pyfmb_model *)model, &o->sc->options, o) : NULL;
  Py_XDECREF(model);
  return d;
}

/* stepper(): the scenario's integrator with its tolerances. */
static PyObject *scenario_stepper(pyfmb_scenario *o, PyObject *noargs) {
  (void)noargs;
  pyfmb_stepper *s = PyObject_New(pyfmb_stepper, &pyfmb_stepper_type);
  if (!s)
    return NULL;
  fmb_stepper_options_default(&s->opt);
  s->opt.rtol = o->sc->rtol != 0 ? o->sc->rtol : s->opt.rtol;
  s->opt.atol = o->sc->atol != 0 ? o->sc->atol : s->opt.atol;
  s->opt.t_stop = o->sc->t_final;
  s->method = o->sc->method;
  s->s = NULL, s->n = 0, s->busy = 0;
  return (PyObject *)s;
}

static PyMethodDef scenario_methods[] = {
    {"data", (PyCFunction)scenario_data, METH_NOARGS,
     "a Data with the scenario's options, initial state and inputs"},
    {"stepper", (PyCFunction)scenario_stepper, METH_NOARGS, "the scenario's integrator"},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef scenario_getset[] = {
    {"model", (getter)scenario_model, NULL, "the scenario's Model", NULL},
    {"dt", (getter)scenario_get, NULL, "step (s)", "dt"},
    {"t_final", (getter)scenario_get, NULL, "final time (s)", "t_final"},
    {"output_every", (getter)scenario_get, NULL, "a row every k steps", "output_every"},
    {"method", (getter)scenario_get, NULL, "integrator name", "method"},
    {"file", (getter)scenario_get, NULL, "the scenario file", "file"},
    {"has_mission", (getter)scenario_get, NULL, "has a mission: section", "has_mission"},
    {"state0", (getter)scenario_get, NULL, "initial state (a copy)", "state0"},
    {NULL, NULL, NULL, NULL, NULL}};

PyTypeObject pyfmb_scenario_type = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "flexmb.Scenario",
    .tp_basicsize = sizeof(pyfmb_scenario),
    .tp_dealloc = (destructor)scenario_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Scenario(path, overrides=()): a scenario file loaded",
    .tp_methods = scenario_methods,
    .tp_getset = scenario_getset,
    .tp_init = (initproc)scenario_init,
    .tp_new = PyType_GenericNew,
};
