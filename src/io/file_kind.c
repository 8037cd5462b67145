/* What a file is, from its top-level `format:` line (or, for an XML document, its root
 * element: `<robot>` is a URDF robot description), and the files it names besides itself. */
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
    {FMB_FILE_URDF, "", "a URDF robot description"}, /* told by their root element */
    {FMB_FILE_XML, "", "an XML document"},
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

/* XML: the text before the root element (an XML declaration, processing instructions,
 * comments, a document type with its internal subset) and the root element's name, read
 * here without a parser: the parser (libxml2, urdf_read.c) judges the document when it is
 * loaded. */
#define XML_HEAD_MAX (1 << 20) /* the root element looked for in the first megabyte */

static const char *skip_past(const char *s, const char *end, const char *close, int *line) {
  size_t k = strlen(close);
  for (; s + k <= end; s++) {
    if (!strncmp(s, close, k))
      return s + k;
    *line += *s == '\n';
  }
  return NULL;
}

/* The root element's name into name and its line into *line; 1 if found in text[0..n). */
static int xml_root(const char *s, size_t n, char *name, size_t cap, int *line) {
  const char *end = s + n;
  *line = 1;
  if (n >= 3 && !memcmp(s, "\xef\xbb\xbf", 3))
    s += 3;
  while (s && s < end) {
    if (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') {
      *line += *s++ == '\n';
    } else if (*s != '<' || s + 1 >= end) {
      return 0;
    } else if (s[1] == '?') {
      s = skip_past(s + 2, end, "?>", line);
    } else if (end - s >= 4 && !strncmp(s, "<!--", 4)) {
      s = skip_past(s + 4, end, "-->", line);
    } else if (s[1] == '!') { /* <!DOCTYPE ... [ internal subset ] > */
      int depth = 0;
      for (s += 2; s < end && (depth || *s != '>'); s++) {
        depth += (*s == '[') - (*s == ']');
        *line += *s == '\n';
      }
      s = s < end ? s + 1 : NULL;
    } else {
      size_t len = strcspn(s + 1, " \t\r\n/>");
      if (s + 1 + len >= end || len == 0)
        return 0;
      snprintf(name, cap, "%.*s", (int)len, s + 1);
      return 1;
    }
  }
  return 0;
}

/* A file whose first character other than white space is '<': an XML document, told by its
 * root element. The kind stays FMB_FILE_UNKNOWN when the root is not in the first megabyte. */
static void xml_kind(FILE *fp, fmb_file_info *info) {
  char *text = malloc(XML_HEAD_MAX);
  if (!text)
    return;
  rewind(fp);
  size_t n = fread(text, 1, XML_HEAD_MAX, fp);
  if (xml_root(text, n, info->format, sizeof info->format, &info->format_line))
    info->kind = strcmp(info->format, "robot") ? FMB_FILE_XML : FMB_FILE_URDF;
  else
    info->format[0] = '\0', info->format_line = 0;
  free(text);
}

/* 1 if the file's first character other than white space (and a byte-order mark) is '<'. */
static int starts_xml(FILE *fp) {
  int c = getc(fp);
  if (c == 0xef && getc(fp) == 0xbb && getc(fp) == 0xbf)
    c = getc(fp);
  while (c == ' ' || c == '\t' || c == '\r' || c == '\n')
    c = getc(fp);
  rewind(fp);
  return c == '<';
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
  if (starts_xml(fp)) { /* no YAML file begins with '<' */
    xml_kind(fp, info);
    fclose(fp);
    return info->kind;
  }
  char *line = NULL;
  size_t cap = 0;
  int lineno = 0, have_format = 0;
  while (getline(&line, &cap, fp) > 0) {
    lineno++;
    if (!have_format && top_value(line, "format", info->format, sizeof info->format)) {
      have_format = 1, info->format_line = lineno, info->kind = FMB_FILE_OTHER;
      for (int k = 0; k < NFORMATS; k++)
        if (formats[k].format[0] && !strcmp(info->format, formats[k].format))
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
