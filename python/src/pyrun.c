/* flexmb.run and flexmb.read_csv: a scenario run by the library's drivers into a table of
 * columns (bindings/run_table.h), with the GIL released while it runs. */
#include "pyflexmb.h"

#include "run_table.h"

/* (names, columns) of t; the columns are new arrays. */
static PyObject *table_tuple(const fmb_table *t) {
  PyObject *names = PyTuple_New(t->ncols), *cols = PyList_New(t->ncols);
  for (int c = 0; names && cols && c < t->ncols; c++) {
    PyObject *s = PyUnicode_FromString(t->names[c]);
    PyObject *a = pyfmb_array_copy(t->values + (size_t)c * (size_t)t->nrows, t->nrows);
    PyTuple_SET_ITEM(names, c, s ? s : Py_NewRef(Py_None));
    PyList_SET_ITEM(cols, c, a ? a : Py_NewRef(Py_None));
    if (!s || !a)
      Py_CLEAR(names);
  }
  if (!names || !cols) {
    Py_XDECREF(names), Py_XDECREF(cols);
    return NULL;
  }
  return Py_BuildValue("(NN)", names, cols);
}

/* The overrides "PATH=VALUE" of a sequence of strings, into spec[n] (borrowed from seq). */
static int override_specs(PyObject *seq, const char ***spec, int *n) {
  *spec = NULL, *n = 0;
  if (!seq || seq == Py_None)
    return 0;
  Py_ssize_t len = PySequence_Fast_GET_SIZE(seq);
  if (!(*spec = PyMem_Calloc((size_t)(len > 0 ? len : 1), sizeof **spec))) {
    PyErr_NoMemory();
    return -1;
  }
  for (Py_ssize_t i = 0; i < len; i++) {
    PyObject *it = PySequence_Fast_GET_ITEM(seq, i);
    if (!((*spec)[i] = PyUnicode_Check(it) ? PyUnicode_AsUTF8(it) : NULL)) {
      if (!PyErr_Occurred())
        PyErr_SetString(PyExc_TypeError, "overrides are strings 'PATH=VALUE'");
      return -1;
    }
  }
  *n = (int)len;
  return 0;
}

PyObject *pyfmb_run(PyObject *self, PyObject *args, PyObject *kw) {
  static char *kws[] = {"scenario", "overrides", "output", NULL};
  const char *scenario, *output = NULL;
  PyObject *ov = NULL;
  (void)self;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "s|Oz:run", kws, &scenario, &ov, &output))
    return NULL;
  PyObject *seq = ov && ov != Py_None ? PySequence_Fast(ov, "overrides: a list of strings") : NULL;
  const char **spec;
  int n;
  if ((ov && ov != Py_None && !seq) || override_specs(seq, &spec, &n) < 0) {
    Py_XDECREF(seq);
    return NULL;
  }
  fmb_table t;
  fmb_error err;
  PyThreadState *ts = PyEval_SaveThread(); /* the whole run, without the GIL */
  fmb_status st = fmb_table_run(scenario, spec, n, output, &t, &err);
  PyEval_RestoreThread(ts);
  PyMem_Free(spec);
  Py_XDECREF(seq);
  if (st != FMB_OK)
    return pyfmb_raise(&err);
  PyObject *tab = table_tuple(&t);
  PyObject *res = tab ? Py_BuildValue("(Os)", tab, t.summary_json) : NULL;
  PyObject *out = res ? Py_BuildValue("(OOOs)", PyTuple_GET_ITEM(tab, 0), PyTuple_GET_ITEM(tab, 1),
                                      PyTuple_GET_ITEM(res, 1), t.kind)
                      : NULL;
  Py_XDECREF(tab), Py_XDECREF(res);
  fmb_table_free(&t);
  return out;
}

PyObject *pyfmb_read_csv(PyObject *self, PyObject *args) {
  const char *path;
  (void)self;
  if (!PyArg_ParseTuple(args, "s:read_csv", &path))
    return NULL;
  fmb_table t;
  fmb_error err;
  PyThreadState *ts = PyEval_SaveThread();
  fmb_status st = fmb_table_read_csv(path, &t, &err);
  PyEval_RestoreThread(ts);
  if (st != FMB_OK)
    return pyfmb_raise(&err);
  PyObject *out = table_tuple(&t);
  fmb_table_free(&t);
  return out;
}
