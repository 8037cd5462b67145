/* Internal: the parts of the study layer shared by its files. */
#ifndef FLEXMB_STUDY_INTERNAL_H
#define FLEXMB_STUDY_INTERNAL_H

#include <stdio.h>

#include "flexmb/study.h"
#include "io/yaml_read.h"

#define FMB_STUDY_MAX_FIXED 16 /* the most overrides a study's set: holds */

/* A scalar value's text, at most FMB_STUDY_TEXT - 1 bytes, into buf. */
fmb_status fmbi_study_scalar(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                             char *buf);
/* grid:, zip: and random: of root into st's parameters and cases (study_cases.c). */
fmb_status fmbi_study_expand(const fmbi_yaml *y, struct fy_node *root, fmb_study *st);
/* optimize: (a mapping at line) into st->optimize (study_optimize.c). */
fmb_status fmbi_study_read_optimize(const fmbi_yaml *y, struct fy_node *root, struct fy_node *map,
                                    int line, fmb_study *st);
/* The shortest decimal text that reads back as v ("%.15g" when it does, else "%.17g"). */
void fmbi_study_number(double v, char *buf, size_t n);

/* One case to run: its id and its overrides (the study's fixed ones come first). */
typedef struct fmbi_study_job {
  char id[FMB_STUDY_ID];
  int n;
  const char (*path)[FMB_STUDY_PATH];
  const char (*value)[FMB_STUDY_TEXT];
} fmbi_study_job;

/* Run jobs[0..n-1] with ex's workers (study_exec.c); a job whose result DIR holds is skipped.
 * Each finished job leaves DIR/cases/ID/result.tsv. *n_failed counts the failed ones. share:
 * the sweep's modal share, given to each case a kept worker runs (NULL: none). */
fmb_status fmbi_study_exec_jobs(const fmb_study *st, const fmb_study_exec *ex,
                                fmb_modal_share *share, const fmbi_study_job *jobs, int n,
                                int *n_failed, fmb_error *err);

/* The processes that run the cases (study_workers.c): kept worker processes that run case
 * after case in themselves with ex->run, else one fork and exec of ex->exe per case. At most
 * ex->workers at once. */
typedef struct fmbi_study_launcher fmbi_study_launcher;
fmbi_study_launcher *fmbi_study_launcher_new(const fmb_study *st, const fmb_study_exec *ex,
                                             fmb_modal_share *share, const fmbi_study_job *jobs,
                                             int n_jobs);
/* Start jobs[i] (its directory made); 0 on success, -1 (errno) when it cannot start. */
int fmbi_study_launch(fmbi_study_launcher *l, int i);
/* Wait until a case ends: 1 with *job and its wait status *ws; 0 when a signal came first
 * (or a process not ours ended); -1 when none runs. */
int fmbi_study_launcher_wait(fmbi_study_launcher *l, int *job, int *ws);
/* SIGTERM to the running cases. */
void fmbi_study_launcher_stop(fmbi_study_launcher *l);
/* End the workers (after the cases). */
void fmbi_study_launcher_free(fmbi_study_launcher *l);

/* A result read back: its status text, message, and metrics (key, value text). */
typedef struct fmbi_study_result {
  char status[32];
  char message[1024];
  int n;
  char (*key)[FMB_STUDY_PATH];
  char (*val)[40];
} fmbi_study_result;
/* DIR/cases/ID/result.tsv into r (0 when there is none). */
int fmbi_study_result_read(const char *dir, const char *id, fmbi_study_result *r);
void fmbi_study_result_free(fmbi_study_result *r);
/* The numeric and boolean leaves of a summary JSON text, each key path joined with dots (an
 * array item as key[i]), into r (appended). 0 on success, -1 when the text is not JSON. */
int fmbi_study_flatten_json(const char *text, fmbi_study_result *r);

/* The case list DIR/cases.tsv: a header "case\tPATH..." and one line "ID\tVALUE..." per case
 * (append: lines added to an existing list). */
fmb_status fmbi_study_write_cases(const char *dir, const char (*params)[FMB_STUDY_PATH],
                                  int n_params, const char (*ids)[FMB_STUDY_ID],
                                  const char (*values)[FMB_STUDY_TEXT], int n, int append,
                                  fmb_error *err);
/* fmb_study_summarize; all 0: the rows of the cases that have a result (a shard's). */
fmb_status fmbi_study_summarize_some(const char *out, const char *const *dirs, int n_dirs, int all,
                                     fmb_error *err);
/* The optimization of st (study_optimize.c): rounds of cases through fmbi_study_exec_jobs,
 * the answer in DIR/optimize.json. */
fmb_status fmbi_study_optimize_run(const fmb_study *st, const fmb_study_exec *ex,
                                   fmb_modal_share *share, int *n_failed, fmb_error *err);

/* In a process forked from the lock's holder (a kept worker): its copy of the lock's
 * descriptor closed, so that only the holder keeps DIR locked (a worker that outlives the
 * sweep by a moment never holds it). */
void fmbi_study_lock_close_inherited(const fmb_study_lock *l);

/* "DIR/a/b" into buf; 0 when it does not fit. */
int fmbi_study_path(char *buf, size_t n, const char *dir, const char *a, const char *b);
/* mkdir -p of one level; 0 on success or when it exists. */
int fmbi_study_mkdir(const char *path);

struct fmbi_field;
/* The field tables of the study reader (study_file.c), NULL-terminated. */
const struct fmbi_field *const *fmbi_study_tables(void);

#endif
