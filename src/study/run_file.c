/* Any scenario file, run by what it is: the one dispatch of the CLI's and the bindings' runs,
 * in two steps (load, then run) so that a caller can say what the loader doubts before the
 * run starts. */
#include <stdlib.h>

#include "flexmb/study.h"
#include "util/errors.h"

static fmb_status nomem(fmb_error *err, const char *path) {
  return fmb_errorf(err, FMB_ERR_NOMEM, path, 0, "", "out of memory");
}

void fmb_loaded_run_free(fmb_loaded_run *lr) {
  if (!lr)
    return;
  fmb_capture_scenario_free(lr->capture);
  fmb_scenario_free(lr->scenario);
  free(lr->mission);
  free(lr->mission_summary);
  free(lr->capture_report);
  if (lr->report && !lr->mission_summary && !lr->capture_report)
    free(lr->report);
  free(lr);
}

/* A capture scenario, its report ready. */
static fmb_status load_capture(fmb_loaded_run *lr, const char *path, const fmb_load_options *opt,
                               fmb_error *err) {
  if (!(lr->capture = fmb_capture_scenario_load_opts(path, opt, err)))
    return err->status;
  if (!(lr->capture_report = calloc(1, sizeof *lr->capture_report)))
    return nomem(err, path);
  lr->kind = FMB_FILE_CAPTURE;
  lr->what = "capture";
  lr->report = &lr->capture_report->run;
  lr->n_warnings = fmb_capture_scenario_warnings(lr->capture, &lr->warnings);
  return FMB_OK;
}

/* A scenario, with or without a mission (whose plan fmb_run_file_exec reads), its report
 * ready. */
static fmb_status load_scenario(fmb_loaded_run *lr, const char *path, const fmb_load_options *opt,
                                fmb_error *err) {
  if (!(lr->scenario = fmb_scenario_load_opts(path, opt, err)))
    return err->status;
  lr->kind = FMB_FILE_SCENARIO;
  lr->n_warnings = lr->scenario->n_warnings;
  lr->warnings = lr->scenario->warnings;
  if (fmb_scenario_has_mission(lr->scenario)) {
    lr->what = "mission";
    if (!(lr->mission_summary = calloc(1, sizeof *lr->mission_summary)))
      return nomem(err, path);
    lr->report = &lr->mission_summary->run;
  } else {
    lr->what = "run";
    if (!(lr->report = calloc(1, sizeof *lr->report)))
      return nomem(err, path);
  }
  return FMB_OK;
}

fmb_loaded_run *fmb_run_file_load(const char *path, fmb_file_format as, const fmb_load_options *opt,
                                  fmb_error *err) {
  fmb_error_clear(err);
  fmb_loaded_run *lr = calloc(1, sizeof *lr);
  if (!lr) {
    nomem(err, path);
    return NULL;
  }
  fmb_file_info info;
  if (as != FMB_FILE_SCENARIO && as != FMB_FILE_CAPTURE)
    as = fmb_file_kind(path, &info) == FMB_FILE_CAPTURE ? FMB_FILE_CAPTURE : FMB_FILE_SCENARIO;
  fmb_status st =
      as == FMB_FILE_CAPTURE ? load_capture(lr, path, opt, err) : load_scenario(lr, path, opt, err);
  if (st == FMB_OK)
    st = fmb_overrides_check_used(opt ? opt->overrides : NULL, err);
  if (st != FMB_OK) {
    fmb_loaded_run_free(lr);
    return NULL;
  }
  return lr;
}

fmb_status fmb_run_file_exec(fmb_loaded_run *lr, const fmb_run_options *opt, const char *csv,
                             fmb_error *err) {
  fmb_run_options defaults;
  if (!opt)
    fmb_run_options_default(&defaults), opt = &defaults;
  fmb_error_clear(err);
  if (lr->capture)
    return fmb_capture_run(lr->capture, opt, csv, lr->capture_report, err);
  if (!lr->mission_summary)
    return fmb_run_scenario(lr->scenario, opt, csv, lr->report, err);
  fmb_status st = FMB_OK;
  if (!lr->mission) { /* the plan, once: a loaded mission may run again */
    if (!(lr->mission = malloc(sizeof *lr->mission)))
      return nomem(err, lr->scenario->file);
    if ((st = fmb_mission_load(lr->scenario, lr->mission, err)) != FMB_OK) {
      free(lr->mission);
      lr->mission = NULL;
      return st;
    }
  }
  return fmb_mission_run(lr->scenario, lr->mission, opt, csv, lr->mission_summary, err);
}

fmb_status fmb_run_file(const char *path, const fmb_run_options *opt, fmb_overrides *o,
                        const char *csv, const char **ran, fmb_error *err) {
  fmb_load_options lo;
  fmb_load_options_default(&lo);
  lo.overrides = o;
  fmb_loaded_run *lr = fmb_run_file_load(path, FMB_FILE_UNKNOWN, &lo, err);
  fmb_status st = lr ? fmb_run_file_exec(lr, opt, csv, err) : err->status;
  if (st != FMB_OK)
    fmb_overrides_locate(o, err);
  if (ran)
    *ran = lr ? lr->what : "";
  fmb_loaded_run_free(lr);
  return st;
}
