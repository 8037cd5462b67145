/* The command that takes a file, from what it is (fmb_file_kind: its `format:` line): a file
 * given to the wrong command is named with the right one before a loader reads it (a loader
 * checks its own keys before format:, so a capture scenario given to `flexmb run` would else
 * be reported as an unknown field of a plain one). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* How a file of each kind is used ("%s": its path) */
static const char *hint(fmb_file_format kind) {
  switch (kind) {
  case FMB_FILE_MODEL:
    return "a scenario names it with model:, flexmb eval %s STATES.csv takes it";
  case FMB_FILE_SCENARIO:
    return "run it with flexmb run %s -o OUT.csv";
  case FMB_FILE_CAPTURE:
    return "run it with flexmb capture %s -o OUT.csv";
  case FMB_FILE_MODAL:
    return "a model's flexible body names it with modal:";
  case FMB_FILE_STUDY:
    return "run its cases with flexmb sweep %s -o DIR";
  case FMB_FILE_URDF:
    return "flexmb info %s reads it as a model (its root link fixed at the world origin), and a "
           "model file takes it with urdf: [{file: ..., parent: B0}]";
  default:
    return "";
  }
}

static int is_scenario(fmb_file_format k) {
  return k == FMB_FILE_SCENARIO || k == FMB_FILE_CAPTURE;
}

/* A scenario's model path as a loader resolves it: relative to the scenario's folder. */
static void model_path(const char *scenario, const char *model, char *out, size_t n) {
  const char *slash = strrchr(scenario, '/');
  if (model[0] == '/' || !slash)
    snprintf(out, n, "%s", model);
  else
    snprintf(out, n, "%.*s/%s", (int)(slash - scenario), scenario, model);
}

int fmb_cli_file_expect(const char *cmd, const char *path, const fmb_file_info *info,
                        fmb_file_format want, const char *takes) {
  if (info->kind == want || info->kind == FMB_FILE_UNKNOWN || info->kind == FMB_FILE_OTHER)
    return 0;
  int xml = info->kind == FMB_FILE_URDF || info->kind == FMB_FILE_XML;
  if (xml && want == FMB_FILE_MODEL)
    return 0; /* the model loader reads a URDF, and names another XML document's root */
  char wanted[160], found[160];
  if (xml)
    snprintf(found, sizeof found, "an XML document whose root element is <%s>", info->format);
  else
    snprintf(found, sizeof found, "%s (format: %s)", fmb_file_format_what(info->kind),
             fmb_file_format_name(info->kind));
  if (info->kind == FMB_FILE_URDF)
    snprintf(found, sizeof found, "a URDF robot description (root element <robot>)");
  if (!takes)
    snprintf(wanted, sizeof wanted, "%s (format: %s)", fmb_file_format_what(want),
             fmb_file_format_name(want));
  fmb_error err;
  fmb_errorf(&err, FMB_ERR_INPUT, path, info->format_line, "",
             "this is %s, and flexmb %s takes %s%s", found, cmd, takes ? takes : wanted,
             info->kind == FMB_FILE_XML ? "" : ": ");
  if (want == FMB_FILE_MODEL && is_scenario(info->kind) && info->model[0] && !strcmp(cmd, "eval")) {
    char model[FMB_PATH_MAX + 8];
    model_path(path, info->model, model, sizeof model);
    fmb_error_append(&err, "this scenario's model (line %d) is %s: flexmb %s %s STATES.csv",
                     info->model_line, model, cmd, model);
  } else {
    fmb_error_append(&err, hint(info->kind), path);
  }
  return fmb_cli_report(&err);
}

/* A reader's warnings (a URDF's friction ignored, the elements it read past), on stderr as
 * flexmb run prints them. */
static void print_warnings(const fmb_error *w, int n) {
  for (int i = 0; i < n; i++) {
    char buf[2048];
    fprintf(stderr, "flexmb: warning: %s\n", fmb_error_format(&w[i], buf, sizeof buf));
  }
}

int fmb_cli_load_model_source(const char *cmd, const char *path, fmb_model **m, fmb_scenario **sc) {
  fmb_file_info info;
  fmb_error err;
  *m = NULL, *sc = NULL;
  if (fmb_file_kind(path, &info) != FMB_FILE_SCENARIO) {
    int rc = fmb_cli_file_expect(cmd, path, &info, FMB_FILE_MODEL,
                                 "a model file (format: flexmb-model), a URDF robot description "
                                 "or a scenario (format: flexmb-scenario)");
    if (rc)
      return rc;
    fmb_error *warnings = NULL;
    int n_warnings = 0;
    *m = fmb_model_load_warn(path, &err, &warnings, &n_warnings);
    print_warnings(warnings, n_warnings);
    free(warnings);
    return *m ? 0 : fmb_cli_report(&err);
  }
  if (!(*sc = fmb_scenario_load(path, &err)))
    return fmb_cli_report(&err);
  print_warnings((*sc)->warnings, (*sc)->n_warnings);
  *m = (*sc)->model;
  return 0;
}
