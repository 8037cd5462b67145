/* What a file is, from its top-level `format:` line, and the command that takes it: a file
 * given to the wrong command is named with the right one before a loader reads it (a loader
 * checks its own keys before format:, so a capture scenario given to `flexmb run` would else
 * be reported as an unknown field of a plain one). */
#define _POSIX_C_SOURCE 200809L /* getline */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "util/errors.h"
#include "util/input_file.h"

static const struct {
  const char *format;
  fmb_cli_file_kind kind;
  const char *what; /* the kind of file, for messages */
  const char *hint; /* how such a file is used ("%s": its path) */
} kinds[] = {
    {"flexmb-model", FMB_CLI_FILE_MODEL, "a model file",
     "a scenario names it with model:, flexmb eval %s STATES.csv takes it"},
    {"flexmb-scenario", FMB_CLI_FILE_SCENARIO, "a scenario",
     "run it with flexmb run %s -o OUT.csv"},
    {"flexmb-capture", FMB_CLI_FILE_CAPTURE, "a capture scenario",
     "run it with flexmb capture %s -o OUT.csv"},
    {"flexmb-modal", FMB_CLI_FILE_MODAL, "a modal data file",
     "a model's flexible body names it with modal:"},
    {"flexmb-study", FMB_CLI_FILE_STUDY, "a study file",
     "run its cases with flexmb sweep %s -o DIR"},
};
#define NKINDS (int)(sizeof kinds / sizeof kinds[0])

/* The value of a top-level "key: value" line (key at column 0), trimmed, without a comment
 * or quotes, into buf; 1 if line is that key's, else 0. */
static int top_value(const char *line, const char *key, char *buf, size_t n) {
  size_t k = strlen(key);
  if (strncmp(line, key, k) || line[k] != ':')
    return 0;
  const char *s = line + k + 1;
  s += strspn(s, " \t");
  size_t len = strcspn(s, "#\r\n");
  while (len > 0 && (s[len - 1] == ' ' || s[len - 1] == '\t'))
    len--;
  if (len >= 2 && (s[0] == '"' || s[0] == '\'') && s[len - 1] == s[0])
    s++, len -= 2;
  snprintf(buf, n, "%.*s", (int)len, s);
  return 1;
}

static int is_scenario(fmb_cli_file_kind k) {
  return k == FMB_CLI_FILE_SCENARIO || k == FMB_CLI_FILE_CAPTURE;
}

void fmb_cli_file_peek(const char *path, fmb_cli_file_info *info) {
  memset(info, 0, sizeof *info);
  fmb_error scratch; /* a file that cannot be read as text: the loader says why */
  FILE *fp = path ? fmb_input_fopen(path, FMB_INPUT_MAX_YAML, NULL, &scratch) : NULL;
  if (!fp)
    return;
  char *line = NULL;
  size_t cap = 0;
  int lineno = 0, have_format = 0;
  while (getline(&line, &cap, fp) > 0) {
    lineno++;
    if (!have_format && top_value(line, "format", info->format, sizeof info->format)) {
      have_format = 1, info->format_line = lineno, info->kind = FMB_CLI_FILE_OTHER;
      for (int k = 0; k < NKINDS; k++)
        if (!strcmp(info->format, kinds[k].format))
          info->kind = kinds[k].kind;
    } else if (!info->model_line && top_value(line, "model", info->model, sizeof info->model)) {
      info->model_line = lineno;
    }
    if (have_format && (!is_scenario(info->kind) || info->model_line))
      break; /* all a hint needs: a modal file is not read to its end */
  }
  free(line);
  fclose(fp);
  if (!have_format)
    info->kind = FMB_CLI_FILE_UNKNOWN;
}

static int kind_index(fmb_cli_file_kind kind) {
  for (int k = 0; k < NKINDS; k++)
    if (kinds[k].kind == kind)
      return k;
  return 0;
}

/* A scenario's model path as a loader resolves it: relative to the scenario's folder. */
static void model_path(const char *scenario, const char *model, char *out, size_t n) {
  const char *slash = strrchr(scenario, '/');
  if (model[0] == '/' || !slash)
    snprintf(out, n, "%s", model);
  else
    snprintf(out, n, "%.*s/%s", (int)(slash - scenario), scenario, model);
}

int fmb_cli_file_expect(const char *cmd, const char *path, const fmb_cli_file_info *info,
                        fmb_cli_file_kind want, const char *takes) {
  if (info->kind == want || info->kind == FMB_CLI_FILE_UNKNOWN || info->kind == FMB_CLI_FILE_OTHER)
    return 0;
  int got = kind_index(info->kind), w = kind_index(want);
  char wanted[160];
  if (!takes)
    snprintf(wanted, sizeof wanted, "%s (format: %s)", kinds[w].what, kinds[w].format);
  fmb_error err;
  fmb_errorf(&err, FMB_ERR_INPUT, path, info->format_line, "",
             "this is %s (format: %s), and flexmb %s takes %s: ", kinds[got].what,
             kinds[got].format, cmd, takes ? takes : wanted);
  if (want == FMB_CLI_FILE_MODEL && is_scenario(info->kind) && info->model[0] &&
      !strcmp(cmd, "eval")) {
    char model[FMB_PATH_MAX + 8];
    model_path(path, info->model, model, sizeof model);
    fmb_error_append(&err, "this scenario's model (line %d) is %s: flexmb %s %s STATES.csv",
                     info->model_line, model, cmd, model);
  } else {
    fmb_error_append(&err, kinds[got].hint, path);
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
  fmb_cli_file_info info;
  fmb_error err;
  *m = NULL, *sc = NULL;
  fmb_cli_file_peek(path, &info);
  if (info.kind != FMB_CLI_FILE_SCENARIO) {
    int rc = fmb_cli_file_expect(cmd, path, &info, FMB_CLI_FILE_MODEL,
                                 "a model file (format: flexmb-model) or a scenario "
                                 "(format: flexmb-scenario)");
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
