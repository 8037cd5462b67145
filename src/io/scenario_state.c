/* A scenario beyond its reading (scenario_file.c and scenario_prescribed.c parse): the
 * initial state made from the values "initial:" names (Euler angles and their rates, or a
 * quaternion hinge's own entries), the input and prescribed-motion functions the engine
 * calls, the reader's warnings, and the scenario's release. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "flexmb/files.h"
#include "io/load_options.h"
#include "io/scenario_read.h"
#include "util/errors.h"

int fmb_scenario_inputs(double t, const double *state, double *tau, double *wrench, void *user) {
  const fmb_scenario *sc = user;
  (void)state;
  int ny = fmb_model_ny(sc->model), n = fmb_model_nbody(sc->model);
  for (int i = 0; i < ny; i++)
    if (sc->hinge_input[i])
      tau[i] += fmb_signal_eval(sc->hinge_input[i], t);
  for (int i = 0; i < 6 * n; i++)
    if (sc->wrench_input[i])
      wrench[i] += fmb_signal_eval(sc->wrench_input[i], t);
  return 0;
}

int fmbi_scenario_initial_size(const fmb_model *m) {
  return 2 * fmb_model_ny(m) + fmb_model_nstate(m);
}

int fmbi_scenario_initial_direct(const fmb_model *m, const char *name) {
  int k = fmb_model_find_state(m, name), nq = fmb_model_nq(m);
  if (k < 0 || k >= nq + fmb_model_ny(m) || fmb_model_nq(m) == fmb_model_ny(m))
    return -1;
  /* only the quaternion and omega entries: the others are coordinates or their rates */
  for (int j = 0; j < fmb_model_nhinge(m); j++) {
    if (fmb_model_hinge_attitude(m, j) != FMB_ATTITUDE_QUATERNION)
      continue;
    int q0 = fmb_model_hinge_qoff(m, j) + 3, w0 = nq + fmb_model_hinge_yoff(m, j) + 3;
    if ((k >= q0 && k < q0 + 4) || (k >= w0 && k < w0 + 3))
      return k;
  }
  return -1;
}

int fmbi_scenario_initial_finish(const fmb_model *m, const double *buf, const char *set,
                                 double *state0, char *msg, size_t msgsz) {
  int ny = fmb_model_ny(m), nq = fmb_model_nq(m), ns = fmb_model_nstate(m);
  const double *direct = buf + 2 * ny;
  const char *dset = set + 2 * ny;
  for (int j = 0; j < fmb_model_nhinge(m); j++) {
    if (fmb_model_hinge_attitude(m, j) != FMB_ATTITUDE_QUATERNION)
      continue;
    int q0 = fmb_model_hinge_qoff(m, j) + 3, iy = fmb_model_hinge_yoff(m, j) + 3, nset = 0;
    for (int k = 0; k < 4; k++)
      nset += dset[q0 + k];
    int angles = set[iy] || set[iy + 1] || set[iy + 2];
    int rates = set[ny + iy] || set[ny + iy + 1] || set[ny + iy + 2];
    int omega = dset[nq + iy] || dset[nq + iy + 1] || dset[nq + iy + 2];
    const char *h = fmb_model_hinge_name(m, j);
    if (nset && nset < 4)
      return snprintf(msg, msgsz, "the quaternion of hinge %s needs its four components (%s)", h,
                      fmb_model_state_name(m, q0)),
             FMB_ERR_INPUT;
    if (nset && angles)
      return snprintf(msg, msgsz,
                      "hinge %s is given both Euler angles and a quaternion: give one of them", h),
             FMB_ERR_INPUT;
    if (omega && rates)
      return snprintf(msg, msgsz,
                      "hinge %s is given both Euler-angle rates and omega: give one of them", h),
             FMB_ERR_INPUT;
    double n2 = 0;
    for (int k = 0; nset && k < 4; k++)
      n2 += direct[q0 + k] * direct[q0 + k];
    if (nset && !(n2 > 1e-300 && isfinite(n2)))
      return snprintf(msg, msgsz, "the quaternion of hinge %s has no finite, non-zero norm", h),
             FMB_ERR_INPUT;
  }
  fmb_state_from_euler_form(m, buf, buf + ny, state0);
  for (int k = 0; k < ns; k++)
    if (dset[k])
      state0[k] = direct[k];
  fmb_state_normalize_quats(m, state0);
  return FMB_OK;
}

fmbi_coord_kind fmbi_scenario_coord_kind(const fmb_model *m, int iy) {
  for (int j = 0; j < fmb_model_nhinge(m); j++) {
    int k = iy - fmb_model_hinge_yoff(m, j);
    if (k < 0 || k >= fmb_model_hinge_ny(m, j))
      continue;
    fmb_hinge_type type = fmb_model_hinge_type(m, j);
    if (type == FMB_HINGE_FREE && k < 6)
      return k < 3 ? FMB_COORD_LENGTH : FMB_COORD_ANGLE;
    if (type == FMB_HINGE_REVOLUTE && k == 0)
      return FMB_COORD_ANGLE;
    if (type == FMB_HINGE_PRISMATIC && k == 0) /* a slide in m (no _deg form) */
      return FMB_COORD_LENGTH;
    return FMB_COORD_MODAL;
  }
  return FMB_COORD_MODAL;
}

void fmbi_scenario_warn(fmb_error **list, int *n, const char *file, int line, const char *where,
                        const char *fmt, ...) {
  fmb_error *l = realloc(*list, sizeof **list * (size_t)(*n + 1));
  if (!l)
    return;
  *list = l;
  fmb_error *w = &l[*n];
  fmb_errorf(w, FMB_OK, file, line, where, "%s", "");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(w->msg, sizeof w->msg, fmt, ap);
  va_end(ap);
  (*n)++;
}

int fmb_scenario_prescribed(double t, const double *state, double *ydd, void *user) {
  const fmb_scenario *sc = user;
  (void)state;
  for (int i = 0; i < fmb_model_ny(sc->model); i++)
    if (sc->prescribed[i])
      ydd[i] = fmb_signal_eval(sc->presc_accel[i], t);
  return 0;
}

void fmb_scenario_free(fmb_scenario *sc) {
  if (!sc)
    return;
  if (sc->model) {
    int ny = fmb_model_ny(sc->model), n = fmb_model_nbody(sc->model);
    for (int i = 0; sc->hinge_input && i < ny; i++)
      fmb_signal_free(sc->hinge_input[i]);
    for (int i = 0; sc->wrench_input && i < 6 * n; i++)
      fmb_signal_free(sc->wrench_input[i]);
    fmbi_scenario_free_prescribed(sc);
    fmb_model_free(sc->model);
  }
  free(sc->hinge_input);
  free(sc->wrench_input);
  free(sc->state0);
  free(sc->columns);
  free(sc->column_lines);
  free(sc->gnc);
  free(sc->act_command);
  free(sc->warnings);
  fmb_file_list_free(sc->inputs);
  fmbi_load_options_release(&sc->load);
  free(sc);
}

void fmbi_scenario_free_prescribed(fmb_scenario *sc) {
  for (int i = 0; sc->presc_accel && sc->model && i < fmb_model_ny(sc->model); i++)
    fmb_signal_free(sc->presc_accel[i]);
  free(sc->presc_accel);
  free(sc->prescribed);
}
