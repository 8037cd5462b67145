/* The results of a study's cases: a run's summary JSON flattened into metrics, one result file
 * per case (DIR/cases/ID/result.tsv), the case list (DIR/cases.tsv) and DIR/summary.csv. */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "study/study_internal.h"
#include "util/errors.h"

int fmbi_study_path(char *buf, size_t n, const char *dir, const char *a, const char *b) {
  int k = b ? snprintf(buf, n, "%s/%s/%s", dir, a, b) : snprintf(buf, n, "%s/%s", dir, a);
  return k > 0 && (size_t)k < n;
}

int fmbi_study_mkdir(const char *path) {
  return mkdir(path, 0777) == 0 || errno == EEXIST ? 0 : -1;
}

static int add_metric(fmbi_study_result *r, const char *key, const char *val, size_t vl) {
  if (r->n == 0 || (r->n >= 16 && (r->n & (r->n - 1)) == 0)) { /* 16, then doubled */
    size_t cap = r->n ? 2 * (size_t)r->n : 16;
    void *k = realloc(r->key, cap * sizeof *r->key),
         *v = k ? realloc(r->val, cap * sizeof *r->val) : NULL;
    if (k)
      r->key = k;
    if (!v)
      return -1;
    r->val = v;
  }
  snprintf(r->key[r->n], FMB_STUDY_PATH, "%s", key);
  snprintf(r->val[r->n], sizeof r->val[0], "%.*s", (int)(vl < 39 ? vl : 39), val);
  r->n++;
  return 0;
}

void fmbi_study_result_free(fmbi_study_result *r) {
  free(r->key);
  free(r->val);
  r->key = NULL, r->val = NULL, r->n = 0;
}

/* ---------------------------------------------------------------------------------------
 * A small JSON reader: the numeric, boolean and null leaves, each with its key path; strings
 * are read past (names and paths, not metrics), and so is the "overrides" block.
 * ------------------------------------------------------------------------------------- */

typedef struct json {
  const char *p;
  fmbi_study_result *r;
} json;

static void ws(json *j) {
  while (isspace((unsigned char)*j->p))
    j->p++;
}

static int skip_string(json *j, char *out, size_t n) {
  size_t k = 0;
  if (*j->p != '"')
    return -1;
  for (j->p++; *j->p && *j->p != '"'; j->p++) {
    if (*j->p == '\\' && j->p[1])
      j->p++;
    if (out && k + 1 < n)
      out[k++] = *j->p;
  }
  if (out)
    out[k] = '\0';
  return *j->p == '"' ? (j->p++, 0) : -1;
}

static int value(json *j, const char *path, int depth);

static int object(json *j, const char *path, int depth) {
  j->p++;
  ws(j);
  while (*j->p && *j->p != '}') {
    char key[FMB_STUDY_PATH], sub[FMB_STUDY_PATH];
    if (skip_string(j, key, sizeof key))
      return -1;
    ws(j);
    if (*j->p++ != ':')
      return -1;
    if (path &&
        snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", key) >= (int)sizeof sub)
      return -1;
    if (value(j, !path || (depth == 0 && !strcmp(key, "overrides")) ? NULL : sub, depth + 1))
      return -1;
    ws(j);
    if (*j->p == ',')
      j->p++, ws(j);
  }
  return *j->p == '}' ? (j->p++, 0) : -1;
}

static int array(json *j, const char *path, int depth) {
  j->p++;
  ws(j);
  for (int i = 0; *j->p && *j->p != ']'; i++) {
    char sub[FMB_STUDY_PATH];
    if (path && snprintf(sub, sizeof sub, "%s[%d]", path, i) >= (int)sizeof sub)
      return -1;
    if (value(j, path ? sub : NULL, depth + 1))
      return -1;
    ws(j);
    if (*j->p == ',')
      j->p++, ws(j);
  }
  return *j->p == ']' ? (j->p++, 0) : -1;
}

/* A value at path (NULL: read past it). */
static int value(json *j, const char *path, int depth) {
  ws(j);
  if (depth > 32)
    return -1;
  if (*j->p == '{')
    return object(j, path, depth);
  if (*j->p == '[')
    return array(j, path, depth);
  if (*j->p == '"')
    return skip_string(j, NULL, 0);
  const char *s = j->p;
  while (*j->p && !strchr(",}] \t\r\n", *j->p))
    j->p++;
  if (j->p == s)
    return -1;
  return path ? add_metric(j->r, path, s, (size_t)(j->p - s)) : 0;
}

int fmbi_study_flatten_json(const char *text, fmbi_study_result *r) {
  json j = {text, r};
  ws(&j);
  return *j.p == '{' ? object(&j, "", 0) : -1;
}

/* ---------------------------------------------------------------------------------------
 * Result files: "status\tS", "message\tM", then "KEY\tVALUE" per metric
 * ------------------------------------------------------------------------------------- */

int fmbi_study_result_read(const char *dir, const char *id, fmbi_study_result *r) {
  char path[FMB_PATH_MAX], line[1200];
  memset(r, 0, sizeof *r);
  if (!fmbi_study_path(path, sizeof path, dir, "cases", id) || strlen(path) + 12 >= sizeof path)
    return 0;
  strcat(path, "/result.tsv");
  FILE *fp = fopen(path, "r");
  if (!fp)
    return 0;
  while (fgets(line, sizeof line, fp)) {
    line[strcspn(line, "\n")] = '\0';
    char *tab = strchr(line, '\t');
    if (!tab)
      continue;
    *tab = '\0';
    if (!strcmp(line, "status"))
      snprintf(r->status, sizeof r->status, "%s", tab + 1);
    else if (!strcmp(line, "message"))
      snprintf(r->message, sizeof r->message, "%s", tab + 1);
    else
      add_metric(r, line, tab + 1, strlen(tab + 1));
  }
  fclose(fp);
  return r->status[0] != '\0';
}
