/* Batch run of a scenario (§4.1.1 steps (1)-(10)): the scenario's inputs integrated from
 * t = 0 to t_final with CSV output, through the run core (run_core.h), whose default plant
 * is all a plain run needs. */
#include <string.h>

#include "flexmb/run.h"
#include "run/run_core.h"
#include "util/errors.h"

void fmb_run_options_default(fmb_run_options *o) {
  memset(o, 0, sizeof *o);
  o->vtk_every = 1;
  fmb_vtk_options_default(&o->vtk);
}

static fmb_status plain_setup(fmbi_run *r, void *user, fmb_error *err) {
  const fmb_scenario *sc = user;
  fmb_data *d = fmbi_run_data(r);
  fmb_data_set_input(d, fmb_scenario_inputs, user);
  if (sc->n_prescribed == 0)
    return FMB_OK;
  /* prescribed motion (scenario_prescribed.c): the reduced solve of the engine */
  for (int i = 0; i < fmb_model_ny(sc->model); i++)
    if (sc->prescribed[i] && fmb_data_set_prescribed(d, i, 1) != FMB_OK)
      return fmb_errorf(err, FMB_ERR_INPUT, sc->file, 0, "prescribed", "cannot prescribe %s",
                        fmb_model_coord_name(sc->model, i));
  fmb_data_set_prescribe_fn(d, fmb_scenario_prescribed, user);
  return FMB_OK;
}

/* A free-floating system without external wrenches keeps its momentum: every hinge on the
 * inertial frame is free and no body has a wrench input. */
int fmbi_scenario_conserves_momentum(const fmb_scenario *sc) {
  const fmb_model *m = sc->model;
  for (int j = 0; j < fmb_model_nhinge(m); j++)
    if (fmb_model_hinge_parent(m, j) < 0 && fmb_model_hinge_type(m, j) != FMB_HINGE_FREE)
      return 0;
  for (int k = 0; k < 6 * fmb_model_nbody(m); k++)
    if (sc->wrench_input && sc->wrench_input[k])
      return 0;
  return 1;
}

/* The run core's view of a scenario file. */
void fmbi_run_base_from_scenario(const fmb_scenario *sc, fmbi_run_base *b) {
  memset(b, 0, sizeof *b);
  b->file = sc->file;
  b->model_file = sc->model_file;
  b->inputs = sc->inputs;
  b->model = sc->model;
  b->t_final = sc->t_final;
  b->dt = sc->dt;
  b->output_every = sc->output_every;
  b->method = sc->method;
  b->rtol = sc->rtol;
  b->atol = sc->atol;
  b->options = sc->options;
  b->state0 = sc->state0;
  b->momentum_conserved = fmbi_scenario_conserves_momentum(sc);
  b->n_columns = sc->n_columns;
  b->columns = (const char(*)[FMB_NAME_MAX])sc->columns;
  b->column_lines = sc->column_lines;
  b->overrides = sc->load.overrides;
}

fmb_status fmb_run_scenario(const fmb_scenario *sc, const fmb_run_options *ro, const char *csv_path,
                            fmb_run_report *rep, fmb_error *err) {
  static const fmbi_run_hooks hooks = {.what = "run", .restartable = 1, .setup = plain_setup};
  fmbi_run_base base;
  fmbi_run_base_from_scenario(sc, &base);
  return fmbi_run_execute(&base, ro, &hooks, (void *)sc, csv_path, rep, err);
}
