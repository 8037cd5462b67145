/* Any scenario file, run by what it is: the one dispatch of the CLI's and the bindings' runs. */
#include <stdlib.h>

#include "flexmb/capture.h"
#include "flexmb/mission.h"
#include "flexmb/study.h"
#include "util/errors.h"

static fmb_status nomem(fmb_error *err, const char *path) {
  return fmb_errorf(err, FMB_ERR_NOMEM, path, 0, "", "out of memory");
}

static fmb_status run_capture(const char *path, const fmb_run_options *opt, fmb_overrides *o,
                              const char *csv, const char **ran, fmb_error *err) {
  fmb_capture_scenario *cs = fmb_capture_scenario_load(path, err);
  fmb_status st = cs ? fmb_overrides_check_used(o, err) : err->status;
  if (st == FMB_OK) {
    *ran = "capture";
    fmb_capture_run_report *rep = malloc(sizeof *rep);
    st = rep ? fmb_capture_run(cs, opt, csv, rep, err) : nomem(err, path);
    free(rep);
  }
  fmb_capture_scenario_free(cs);
  return st;
}

static fmb_status run_scenario(const char *path, const fmb_run_options *opt, fmb_overrides *o,
                               const char *csv, const char **ran, fmb_error *err) {
  fmb_scenario *sc = fmb_scenario_load(path, err);
  if (!sc)
    return err->status;
  fmb_mission *ms = NULL;
  fmb_status st = FMB_OK;
  if (fmb_scenario_has_mission(sc))
    st = (ms = malloc(sizeof *ms)) ? fmb_mission_load(sc, ms, err) : nomem(err, path);
  if (st == FMB_OK)
    st = fmb_overrides_check_used(o, err);
  if (st == FMB_OK && ms) {
    *ran = "mission";
    fmb_mission_summary *sum = malloc(sizeof *sum);
    st = sum ? fmb_mission_run(sc, ms, opt, csv, sum, err) : nomem(err, path);
    free(sum);
  } else if (st == FMB_OK) {
    *ran = "run";
    fmb_run_report rep;
    st = fmb_run_scenario(sc, opt, csv, &rep, err);
  }
  free(ms);
  fmb_scenario_free(sc);
  return st;
}

fmb_status fmb_run_file(const char *path, const fmb_run_options *opt, fmb_overrides *o,
                        const char *csv, const char **ran, fmb_error *err) {
  const char *kind = "";
  fmb_run_options defaults;
  if (!opt)
    fmb_run_options_default(&defaults), opt = &defaults;
  fmb_error_clear(err);
  fmb_file_info info;
  if (o)
    fmb_overrides_activate(o);
  fmb_status st = fmb_file_kind(path, &info) == FMB_FILE_CAPTURE
                      ? run_capture(path, opt, o, csv, &kind, err)
                      : run_scenario(path, opt, o, csv, &kind, err);
  if (o) {
    if (st != FMB_OK)
      fmb_overrides_locate(o, err);
    fmb_overrides_activate(NULL);
  }
  if (ran)
    *ran = kind;
  return st;
}
