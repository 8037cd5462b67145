/* What a file is, from its top-level `format:` line, and the files it names besides itself. */
#define _POSIX_C_SOURCE 200809L /* getline */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "io/yaml_read.h"
#include "util/input_file.h"
#include "util/output_file.h"

static const struct {
  fmb_file_format kind;
  const char *format;
  const char *what;
} formats[] = {
    {FMB_FILE_MODEL, "flexmb-model", "a model file"},
    {FMB_FILE_SCENARIO, "flexmb-scenario", "a scenario"},
    {FMB_FILE_CAPTURE, "flexmb-capture", "a capture scenario"},
    {FMB_FILE_MODAL, "flexmb-modal", "a modal data file"},
    {FMB_FILE_STUDY, "flexmb-study", "a study file"},
};
#define NFORMATS (int)(sizeof formats / sizeof formats[0])

const char *fmb_file_format_name(fmb_file_format kind) {
  for (int k = 0; k < NFORMATS; k++)
    if (formats[k].kind == kind)
      return formats[k].format;
  return "";
}

const char *fmb_file_format_what(fmb_file_format kind) {
  for (int k = 0; k < NFORMATS; k++)
    if (formats[k].kind == kind)
      return formats[k].what;
  return "";
}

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

fmb_file_format fmb_file_kind(const char *path, fmb_file_info *info) {
  memset(info, 0, sizeof *info);
  fmb_error scratch; /* a file that cannot be read as text: its loader says why */
  FILE *fp = path ? fmb_input_fopen(path, FMB_INPUT_MAX_YAML, NULL, &scratch) : NULL;
  if (!fp)
    return info->kind;
  char *line = NULL;
  size_t cap = 0;
  int lineno = 0, have_format = 0;
  while (getline(&line, &cap, fp) > 0) {
    lineno++;
    if (!have_format && top_value(line, "format", info->format, sizeof info->format)) {
      have_format = 1, info->format_line = lineno, info->kind = FMB_FILE_OTHER;
      for (int k = 0; k < NFORMATS; k++)
        if (!strcmp(info->format, formats[k].format))
          info->kind = formats[k].kind;
    } else if (!info->model_line && top_value(line, "model", info->model, sizeof info->model)) {
      info->model_line = lineno;
    }
    int scenario = info->kind == FMB_FILE_SCENARIO || info->kind == FMB_FILE_CAPTURE;
    if (have_format && (!scenario || info->model_line))
      break; /* all a caller needs: a modal file is not read to its end */
  }
  free(line);
  fclose(fp);
  if (!have_format)
    info->kind = FMB_FILE_UNKNOWN;
  return info->kind;
}
