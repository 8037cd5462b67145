/* A study run: the output directory and its case list, the jobs of this shard, the workers,
 * the summary. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "study/study_internal.h"
#include "util/errors.h"

/* 1 when the files at a and b hold the same text. */
static int same_text(const char *a, const char *b) {
  FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
  int same = fa && fb;
  while (same) { /* both files read in step: equal up to a common end */
    int ca = fgetc(fa), cb = fgetc(fb);
    same = ca == cb;
    if (ca == EOF)
      break;
  }
  if (fa)
    fclose(fa);
  if (fb)
    fclose(fb);
  return same;
}

/* DIR made, its case list written (resume: the one there must be the study's). */
static fmb_status prepare(const fmb_study *st, const fmb_study_exec *ex, char (*ids)[FMB_STUDY_ID],
                          fmb_error *err) {
  char list[FMB_PATH_MAX];
  fmbi_study_path(list, sizeof list, ex->dir, "cases.tsv", NULL);
  int there = access(list, F_OK) == 0;
  if (there && !ex->resume)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, ex->dir,
                      "the directory holds a sweep already: --resume continues it, or choose "
                      "another directory");
  errno = 0;
  if (fmbi_study_mkdir(ex->dir) != 0)
    return fmbi_errorf_errno(err, errno ? errno : EIO, ex->dir, NULL,
                             "cannot create the directory");
  if (st->optimize.enabled)
    return FMB_OK; /* its list grows with its rounds */
  return fmbi_study_write_cases(ex->dir, (const char(*)[FMB_STUDY_PATH])st->params, st->n_params,
                                (const char(*)[FMB_STUDY_ID])ids,
                                (const char(*)[FMB_STUDY_TEXT])st->values, st->n_cases, 0, err);
}

/* The jobs of the cases of this shard: the fixed overrides, then the case's parameters. */
static fmbi_study_job *make_jobs(const fmb_study *st, const fmb_study_exec *ex,
                                 char (*ids)[FMB_STUDY_ID], char (**paths)[FMB_STUDY_PATH],
                                 char (**vals)[FMB_STUDY_TEXT], int *n_jobs) {
  int per = st->n_fixed + st->n_params, n = 0;
  fmbi_study_job *jobs = calloc((size_t)st->n_cases + 1, sizeof *jobs);
  *paths = calloc((size_t)per + 1, sizeof **paths);
  *vals = calloc((size_t)st->n_cases * (size_t)per + 1, sizeof **vals);
  if (!jobs || !*paths || !*vals)
    return free(jobs), NULL;
  for (int k = 0; k < st->n_fixed; k++)
    memcpy((*paths)[k], st->fixed_path[k], FMB_STUDY_PATH);
  for (int k = 0; k < st->n_params; k++)
    memcpy((*paths)[st->n_fixed + k], st->params[k], FMB_STUDY_PATH);
  for (int i = 0; i < st->n_cases; i++) {
    if (i % ex->n_shards != ex->shard)
      continue;
    char(*v)[FMB_STUDY_TEXT] = *vals + (size_t)n * per;
    for (int k = 0; k < st->n_fixed; k++)
      memcpy(v[k], st->fixed_value[k], FMB_STUDY_TEXT);
    for (int k = 0; k < st->n_params; k++)
      memcpy(v[st->n_fixed + k], st->values[(size_t)i * st->n_params + k], FMB_STUDY_TEXT);
    memcpy(jobs[n].id, ids[i], FMB_STUDY_ID);
    jobs[n].n = per;
    jobs[n].path = (const char(*)[FMB_STUDY_PATH]) * paths;
    jobs[n].value = (const char(*)[FMB_STUDY_TEXT])v;
    n++;
  }
  *n_jobs = n;
  return jobs;
}

/* On resume, the case list there (set aside as cases.tsv.old) must be the one just written. */
static fmb_status check_resume(const fmb_study_exec *ex, fmb_error *err) {
  char list[FMB_PATH_MAX], old[FMB_PATH_MAX + 8];
  fmbi_study_path(list, sizeof list, ex->dir, "cases.tsv", NULL);
  snprintf(old, sizeof old, "%s.old", list);
  int same = same_text(old, list);
  rename(old, list);
  return same ? FMB_OK
              : fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, ex->dir,
                           "the directory holds a sweep of other cases (its cases.tsv differs "
                           "from this study's): choose another directory");
}

static char (*case_ids(const fmb_study *st))[FMB_STUDY_ID] {
  char(*ids)[FMB_STUDY_ID] = calloc((size_t)st->n_cases + 1, sizeof *ids);
  for (int i = 0; ids && i < st->n_cases; i++)
    fmb_study_case_id(st, i, ids[i], sizeof ids[i]);
  return ids;
}

/* On resume, the claims of the cases that have no result (an interrupted run's) go: the
 * processes that share the cases take them again. */
static void clear_claims(const fmb_study_exec *ex, char (*ids)[FMB_STUDY_ID], int n) {
  char cases[FMB_PATH_MAX], cdir[FMB_PATH_MAX], path[FMB_PATH_MAX];
  fmbi_study_path(cases, sizeof cases, ex->dir, "cases", NULL);
  for (int i = 0; i < n; i++) {
    fmbi_study_path(cdir, sizeof cdir, cases, ids[i], NULL);
    fmbi_study_path(path, sizeof path, cdir, "result.tsv", NULL);
    if (access(path, F_OK) == 0)
      continue;
    fmbi_study_path(path, sizeof path, cdir, "claim", NULL);
    remove(path);
  }
}

/* DIR and its case list; on resume the list there must be this study's. */
static fmb_status prepare_dir(const fmb_study *st, const fmb_study_exec *ex,
                              char (*ids)[FMB_STUDY_ID], fmb_error *err) {
  fmb_status s = FMB_OK;
  {
    char list[FMB_PATH_MAX], old[FMB_PATH_MAX + 8];
    fmbi_study_path(list, sizeof list, ex->dir, "cases.tsv", NULL);
    snprintf(old, sizeof old, "%s.old", list);
    int resumed = ex->resume && !st->optimize.enabled && access(list, F_OK) == 0;
    if (resumed)
      rename(list, old);
    s = prepare(st, ex, ids, err);
    if (!s && resumed)
      s = check_resume(ex, err);
    if (!s && resumed)
      clear_claims(ex, ids, st->n_cases);
  }
  return s;
}

/* The lock of DIR for a call that prepares it, unless the caller holds it already: *own is
 * ex with the lock in place; *taken the lock taken here (NULL: none). */
static fmb_status lock_for_call(const fmb_study *st, const fmb_study_exec *ex, int prepares,
                                fmb_study_exec *own, fmb_study_lock **taken, fmb_error *err) {
  *own = *ex, *taken = NULL;
  if (ex->lock || !prepares)
    return FMB_OK;
  if (!(*taken = fmb_study_lock_take(st, ex->dir, err)))
    return err->status;
  own->lock = *taken;
  return FMB_OK;
}

fmb_status fmb_study_prepare(const fmb_study *st, const fmb_study_exec *ex, fmb_error *err) {
  fmb_study_exec own;
  fmb_study_lock *taken;
  fmb_status s = lock_for_call(st, ex, 1, &own, &taken, err);
  if (s)
    return s;
  char(*ids)[FMB_STUDY_ID] = case_ids(st);
  s = ids ? prepare_dir(st, &own, ids, err)
          : fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  free(ids);
  fmb_study_lock_release(taken);
  return s;
}

/* The sweep's modal share for the cases its kept workers run: the modal files of the study's
 * scenario, read here once, before the workers are forked (the base scenario loaded with the
 * share and let go). A scenario that does not load without the cases' overrides leaves the
 * share empty: each worker keeps what its first case reads. NULL when out of memory (the
 * cases then read their files themselves). */
static fmb_modal_share *sweep_share(const fmb_study *st) {
  fmb_load_options lo;
  fmb_load_options_default(&lo);
  if (!(lo.modal_share = fmb_modal_share_new()))
    return NULL;
  fmb_error err;
  fmb_file_info info;
  fmb_file_kind(st->scenario, &info);
  if (info.kind == FMB_FILE_CAPTURE)
    fmb_capture_scenario_free(fmb_capture_scenario_load_opts(st->scenario, &lo, &err));
  else if (info.kind == FMB_FILE_SCENARIO)
    fmb_scenario_free(fmb_scenario_load_opts(st->scenario, &lo, &err));
  return lo.modal_share;
}

/* fmb_study_run with DIR locked. */
static fmb_status run_locked(const fmb_study *st, const fmb_study_exec *ex, int write_summary,
                             int *n_failed, fmb_error *err) {
  char(*ids)[FMB_STUDY_ID] = case_ids(st);
  if (!ids)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  fmb_status s = ex->prepare ? prepare_dir(st, ex, ids, err) : FMB_OK;
  fmb_modal_share *share = !s && ex->run ? sweep_share(st) : NULL; /* the sweep's, freed here */
  if (!s && st->optimize.enabled) {
    free(ids);
    s = fmbi_study_optimize_run(st, ex, share, n_failed, err);
    fmb_modal_share_free(share);
    return s;
  }
  char(*paths)[FMB_STUDY_PATH] = NULL;
  char(*vals)[FMB_STUDY_TEXT] = NULL;
  int n = 0;
  fmbi_study_job *jobs = s ? NULL : make_jobs(st, ex, ids, &paths, &vals, &n);
  if (!s && !jobs)
    s = fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  if (!s)
    s = fmbi_study_exec_jobs(st, ex, share, jobs, n, n_failed, err);
  fmb_modal_share_free(share);
  if (!s && write_summary)
    s = fmb_study_finish(st, ex, err);
  free(jobs), free(paths), free(vals), free(ids);
  return s;
}

fmb_status fmb_study_run(const fmb_study *st, const fmb_study_exec *ex, int write_summary,
                         int *n_failed, fmb_error *err) {
  *n_failed = 0;
  fmb_study_exec own;
  fmb_study_lock *taken;
  fmb_status s = lock_for_call(st, ex, ex->prepare, &own, &taken, err);
  if (!s)
    s = run_locked(st, &own, write_summary, n_failed, err);
  fmb_study_lock_release(taken);
  return s;
}

fmb_status fmb_study_finish(const fmb_study *st, const fmb_study_exec *ex, fmb_error *err) {
  (void)st;
  const char *dirs[1] = {ex->dir};
  /* a shard's summary holds the rows of its own cases */
  return fmbi_study_summarize_some(ex->dir, dirs, 1, ex->n_shards == 1, err);
}
