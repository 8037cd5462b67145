/* Study files (format: flexmb-study): the base scenario, the fixed overrides, the parameters
 * (grid, zip, random) expanded into cases (study_cases.c), keep:, optimize:. */
#define _POSIX_C_SOURCE 200809L /* open, fstat */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flexmb/study.h"
#include "io/yaml_fields.h"
#include "io/yaml_read.h"
#include "study/study_internal.h"
#include "util/errors.h"

static const char *const keeps[] = {"summary", "csv", "all", NULL};
static const fmbi_field study_fields[] = {
    FMB_SECTION("format", "flexmb-study"),
    FMB_SECTION("version", "1"),
    FMB_SECTION("scenario", "the base scenario, relative to this file"),
    FMB_SECTION("set", "{PATH: VALUE}: the overrides of every case"),
    FMB_SECTION("grid", "parameters: every combination of their values"),
    FMB_SECTION("zip", "parameters: their values side by side"),
    FMB_SECTION("random", "parameters: random samples"),
    FMB_CHOICE("keep", FMB_FIELD_OR | FMB_FIELD_GOT, keeps, 16,
               "summary (default) | csv | all: what each case leaves"),
    FMB_SECTION("optimize", "a one-parameter optimization instead of cases"),
    FMB_FIELDS_END};

const fmbi_field *const *fmbi_study_tables(void) {
  static const fmbi_field *const tables[] = {study_fields, NULL};
  return tables;
}

/* A key of a mapping pair as text into buf. */
static void key_text(struct fy_node_pair *p, char *buf, size_t n) {
  size_t len = 0;
  struct fy_node *k = fy_node_pair_key(p);
  const char *s = k && fy_node_is_scalar(k) ? fy_node_get_scalar(k, &len) : "";
  snprintf(buf, n, "%.*s", (int)(len < n ? len : n - 1), s ? s : "");
}

/* A scalar value's text (a parameter value, passed on to --set as written). */
fmb_status fmbi_study_scalar(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                             char *buf) {
  if (!n || !fy_node_is_scalar(n) || fmbi_yaml_is_null(n))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                          "a value must be a number or a word, got %s", fmbi_yaml_kind(n));
  return fmbi_yaml_string(y, n, line, where, "value", buf, FMB_STUDY_TEXT);
}

/* set: {PATH: VALUE, ...}: the overrides of every case. */
static fmb_status read_fixed(const fmbi_yaml *y, struct fy_node *map, int line, fmb_study *st) {
  fmb_status s = fmbi_yaml_map(y, map, line, "set", "set");
  int n = s ? 0 : fy_node_mapping_item_count(map);
  if (s)
    return s;
  if (n > FMB_STUDY_MAX_FIXED)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "set", "at most %d overrides",
                          FMB_STUDY_MAX_FIXED);
  st->fixed_path = calloc((size_t)n + 1, sizeof *st->fixed_path);
  st->fixed_value = calloc((size_t)n + 1, sizeof *st->fixed_value);
  if (!st->fixed_path || !st->fixed_value)
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, "set", "out of memory");
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    int kl = fmbi_yaml_line(fy_node_pair_key(p), line);
    key_text(p, st->fixed_path[st->n_fixed], FMB_STUDY_PATH);
    if ((s = fmbi_study_scalar(y, fy_node_pair_value(p), kl, st->fixed_path[st->n_fixed],
                               st->fixed_value[st->n_fixed])))
      return s;
    st->n_fixed++;
  }
  return FMB_OK;
}

/* The study's scenario can be opened and read as a file (an I/O error with errno's text, at
 * the scenario: line, when it cannot: absent, a directory, not allowed). */
static fmb_status scenario_readable(const fmbi_yaml *y, int line, const char *path) {
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC), e = fd < 0 ? errno : 0;
  struct stat sb;
  if (fd >= 0 && (e = fstat(fd, &sb) != 0 ? errno : S_ISDIR(sb.st_mode) ? EISDIR : 0) == 0)
    e = S_ISREG(sb.st_mode) ? 0 : -1;
  if (fd >= 0)
    close(fd);
  if (e < 0)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "scenario",
                          "'%s' is not a regular file: name the scenario file", path);
  if (!e)
    return FMB_OK;
  fmbi_errorf_errno(y->err, e, y->file, "scenario", "cannot open '%s'", path);
  y->err->line = line;
  return FMB_ERR_IO;
}

static fmb_status read_study(const fmbi_yaml *y, struct fy_node *root, void *obj) {
  fmb_study *st = obj;
  snprintf(st->file, sizeof st->file, "%s", y->file);
  fmb_status s = fmbi_yaml_header(y, root, "flexmb-study");
  if (!s)
    s = fmbi_fields_check_keys(y, root, 1, "", study_fields);
  int line = 0;
  struct fy_node *n = NULL;
  char rel[FMB_PATH_MAX];
  if (!s)
    s = fmbi_yaml_require(y, root, 1, "", "scenario", &n, &line);
  if (!s)
    s = fmbi_yaml_string(y, n, line, "scenario", "scenario", rel, sizeof rel);
  if (!s && fmbi_path_join_dir(y->file, rel, st->scenario, sizeof st->scenario) != 0)
    s = fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "scenario", "the path is too long");
  if (!s)
    s = scenario_readable(y, line, st->scenario);
  if (!s && (n = fmbi_yaml_get(root, "set", &line)))
    s = read_fixed(y, n, line, st);
  int keep = -1;
  if (!s)
    s = fmbi_fields_choice(y, root, 1, "keep", study_fields, "keep", &keep, NULL);
  if (keep >= 0)
    st->keep = (fmb_study_keep)keep;
  if (!s && (n = fmbi_yaml_get(root, "optimize", &line)))
    s = fmbi_study_read_optimize(y, root, n, line, st);
  else if (!s)
    s = fmbi_study_expand(y, root, st);
  return s;
}

static void destroy(void *obj) {
  fmb_study_free(obj);
}

fmb_study *fmb_study_load(const char *path, fmb_error *err) {
  return fmbi_yaml_load(path, err, "study file", sizeof(fmb_study), read_study, destroy);
}
