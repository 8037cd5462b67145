/* The case list DIR/cases.tsv and DIR/summary.csv: one row per case (case, status, the
 * parameters, the metrics in the order the cases first give them, message), the same
 * whichever way and in whatever order the cases ran. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "study/study_internal.h"
#include "util/errors.h"
#include "util/output_file.h"

fmb_status fmbi_study_write_cases(const char *dir, const char (*params)[FMB_STUDY_PATH],
                                  int n_params, const char (*ids)[FMB_STUDY_ID],
                                  const char (*values)[FMB_STUDY_TEXT], int n, int append,
                                  fmb_error *err) {
  char path[FMB_PATH_MAX];
  fmbi_study_path(path, sizeof path, dir, "cases.tsv", NULL);
  fmb_output o;
  fmb_status st = fmb_output_check(path, "-o", NULL, NULL, err);
  if (st == FMB_OK && append) { /* more cases of a study: onto the regular file it wrote */
    int fd = fmbi_output_open_fd(path, FMB_OUTPUT_KEEP);
    memset(&o, 0, sizeof o);
    if (fd >= 0 && lseek(fd, 0, SEEK_END) < 0)
      close(fd), fd = -1;
    if (fd == -2 || fd == -3)
      st = fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "-o", "'%s' is %s", path,
                      fd == -2 ? "not a regular file" : "being written by another process");
    else if (fd < 0 || !(o.fp = fdopen(fd, "a"))) {
      st = fmbi_errorf_errno(err, errno, path, NULL, "cannot write the case list");
      if (fd >= 0)
        close(fd);
    }
    fmbi_copy_bounded(o.path, sizeof o.path, path);
    fmbi_copy_bounded(o.tmp, sizeof o.tmp, path);
  } else if (st == FMB_OK) {
    st = fmb_output_open(&o, path, NULL, "-o", err);
  }
  if (st != FMB_OK)
    return st;
  FILE *fp = o.fp;
  if (!append) {
    fprintf(fp, "case");
    for (int k = 0; k < n_params; k++)
      fprintf(fp, "\t%s", params[k]);
    fprintf(fp, "\n");
  }
  for (int i = 0; i < n; i++) {
    fprintf(fp, "%s", ids[i]);
    for (int k = 0; k < n_params; k++)
      fprintf(fp, "\t%s", values[(size_t)i * n_params + k]);
    fprintf(fp, "\n");
  }
  return append ? fmbi_output_close(&o, err) : fmb_output_commit(&o, err);
}

/* The whole text of a file (malloc'd), NULL if it cannot be read. */
static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return NULL;
  size_t cap = 1 << 16, n = 0, got;
  char *buf = malloc(cap + 1);
  while (buf && (got = fread(buf + n, 1, cap - n, fp)) > 0)
    if ((n += got) == cap) {
      char *b = realloc(buf, 2 * cap + 1);
      if (!b)
        free(buf);
      buf = b, cap *= 2;
    }
  fclose(fp);
  if (buf)
    buf[n] = '\0';
  return buf;
}

static void csv_field(FILE *fp, const char *s) {
  if (!strpbrk(s, ",\"\n\r")) {
    fputs(s, fp);
    return;
  }
  fputc('"', fp);
  for (; *s; s++)
    *s == '"' ? fputs("\"\"", fp) : fputc(*s, fp);
  fputc('"', fp);
}

/* The metric columns: every key of the results, in the order the cases first give them. */
static int columns(const fmbi_study_result *res, int n, char (**keys)[FMB_STUDY_PATH]) {
  char(*all)[FMB_STUDY_PATH] = NULL;
  int na = 0;
  for (int i = 0; i < n; i++)
    for (int m = 0; m < res[i].n; m++) {
      int seen = 0;
      for (int k = na - 1; k >= 0 && !seen; k--)
        seen = !strcmp(all[k], res[i].key[m]);
      if (seen)
        continue;
      char(*nk)[FMB_STUDY_PATH] = realloc(all, (size_t)(na + 1) * sizeof *nk);
      if (!nk) {
        free(all);
        return -1;
      }
      all = nk;
      memcpy(all[na++], res[i].key[m], FMB_STUDY_PATH);
    }
  *keys = all;
  return na;
}

static const char *metric(const fmbi_study_result *r, const char *key) {
  for (int m = 0; m < r->n; m++)
    if (!strcmp(r->key[m], key))
      return r->val[m];
  return "";
}

/* The case list of dir: the header's fields (tab-separated, in place) and the lines. */
typedef struct case_list {
  char *text;
  int n_params, n;
  char **head;  /* [1 + n_params]: "case", the parameters */
  char **lines; /* [n] each case's line: "ID\tV1\t..." */
} case_list;

static void list_free(case_list *l) {
  free(l->text), free(l->head), free(l->lines);
}

static int split(char *s, char sep, char **out, int max) {
  int n = 0;
  for (char *p = s; n < max;) {
    out[n++] = p;
    char *q = strchr(p, sep);
    if (!q)
      break;
    *q = '\0', p = q + 1;
  }
  return n;
}

static fmb_status list_read(const char *dir, case_list *l, char **copy, fmb_error *err) {
  char path[FMB_PATH_MAX];
  memset(l, 0, sizeof *l);
  fmbi_study_path(path, sizeof path, dir, "cases.tsv", NULL);
  if (!(l->text = slurp(path)) || !(*copy = strdup(l->text)))
    return fmb_errorf(err, FMB_ERR_INPUT, path, 0, NULL, "no case list: not a sweep's directory");
  int lines = 0;
  for (char *p = l->text; *p; p++)
    lines += *p == '\n';
  l->lines = calloc((size_t)lines + 1, sizeof *l->lines);
  l->head = calloc(FMB_STUDY_PATH, sizeof *l->head);
  if (!l->lines || !l->head)
    return fmb_errorf(err, FMB_ERR_NOMEM, path, 0, NULL, "out of memory");
  int got = split(l->text, '\n', l->lines, lines + 1);
  l->n = got > 0 && !l->lines[got - 1][0] ? got - 2 : got - 1;
  l->n_params = split(l->lines[0], '\t', l->head, FMB_STUDY_PATH) - 1;
  memmove(l->lines, l->lines + 1, (size_t)(l->n > 0 ? l->n : 0) * sizeof *l->lines);
  return FMB_OK;
}

/* One row: case, status, parameters, metrics, message. */
static void write_row(FILE *fp, char *line, int n_params, const fmbi_study_result *r,
                      char (*keys)[FMB_STUDY_PATH], int nk) {
  char *f[FMB_STUDY_PATH];
  int nf = split(line, '\t', f, n_params + 1);
  csv_field(fp, f[0]);
  fputc(',', fp);
  csv_field(fp, r->status);
  for (int k = 1; k <= n_params; k++)
    fputc(',', fp), csv_field(fp, k < nf ? f[k] : "");
  for (int k = 0; k < nk; k++)
    fputc(',', fp), csv_field(fp, metric(r, keys[k]));
  fputc(',', fp);
  csv_field(fp, r->message);
  fputc('\n', fp);
}

static fmb_status write_summary(const char *out, case_list *l, fmbi_study_result *res,
                                fmb_error *err) {
  char(*keys)[FMB_STUDY_PATH] = NULL;
  int nk = columns(res, l->n, &keys);
  char path[FMB_PATH_MAX];
  fmbi_study_path(path, sizeof path, out, "summary.csv", NULL);
  fmb_output o;
  fmb_status st = nk < 0 ? fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory")
                         : fmb_output_create(&o, path, "-o", err);
  if (st != FMB_OK) {
    free(keys);
    return st;
  }
  FILE *fp = o.fp;
  fprintf(fp, "case,status");
  for (int k = 1; k <= l->n_params; k++)
    fputc(',', fp), csv_field(fp, l->head[k]);
  for (int k = 0; k < nk; k++)
    fputc(',', fp), csv_field(fp, keys[k]);
  fprintf(fp, ",message\n");
  for (int i = 0; i < l->n; i++)
    write_row(fp, l->lines[i], l->n_params, &res[i], keys, nk);
  free(keys);
  return fmb_output_commit(&o, err);
}

/* The results of the cases of l, each from the first of dirs that holds it. */
static fmb_status gather(case_list *l, const char *const *dirs, int n_dirs, int all,
                         fmbi_study_result *res, fmb_error *err) {
  int missing = 0;
  char first[FMB_STUDY_ID] = "";
  for (int i = 0; i < l->n; i++) {
    char id[FMB_STUDY_ID];
    snprintf(id, sizeof id, "%.*s", (int)strcspn(l->lines[i], "\t"), l->lines[i]);
    int found = 0;
    for (int d = 0; d < n_dirs && !found; d++)
      found = fmbi_study_result_read(dirs[d], id, &res[i]);
    if (!found && !missing++)
      snprintf(first, sizeof first, "%s", id);
    if (!found && !all) /* a shard: its own cases only */
      memmove(l->lines + i, l->lines + i + 1, (size_t)(l->n - i - 1) * sizeof *l->lines), l->n--,
          i--;
  }
  if (missing && all)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, dirs[0],
                      "%d of the %d cases have no result (the first: %s): a shard missing, or "
                      "a sweep not finished (--resume completes it)",
                      missing, l->n, first);
  return FMB_OK;
}

fmb_status fmb_study_summarize(const char *out, const char *const *dirs, int n_dirs,
                               fmb_error *err) {
  return fmbi_study_summarize_some(out, dirs, n_dirs, 1, err);
}

fmb_status fmbi_study_summarize_some(const char *out, const char *const *dirs, int n_dirs, int all,
                                     fmb_error *err) {
  case_list l;
  char *ref = NULL;
  fmb_status st = list_read(dirs[0], &l, &ref, err);
  for (int d = 1; !st && d < n_dirs; d++) { /* shards of one study share the case list */
    case_list o;
    char *text = NULL;
    st = list_read(dirs[d], &o, &text, err);
    if (!st && strcmp(text, ref))
      st = fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, dirs[d],
                      "its case list differs from %s's: not a shard of the same study", dirs[0]);
    free(text);
    list_free(&o);
  }
  fmbi_study_result *res = st ? NULL : calloc((size_t)l.n + 1, sizeof *res);
  if (!st && !res)
    st = fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  if (!st)
    st = gather(&l, dirs, n_dirs, all, res, err);
  if (!st)
    st = fmbi_output_dir(out, "-o", 1, err);
  int same = 0;
  for (int d = 0; d < n_dirs; d++)
    same |= !strcmp(out, dirs[d]);
  if (!st && !same) { /* a merge: the case list beside its summary */
    char path[FMB_PATH_MAX];
    fmbi_study_path(path, sizeof path, out, "cases.tsv", NULL);
    fmb_output o;
    if ((st = fmb_output_create(&o, path, "-o", err)) == FMB_OK) {
      fputs(ref, o.fp);
      st = fmb_output_commit(&o, err);
    }
  }
  if (!st)
    st = write_summary(out, &l, res, err);
  for (int i = 0; res && i < l.n; i++)
    fmbi_study_result_free(&res[i]);
  free(res);
  free(ref);
  list_free(&l);
  return st;
}
