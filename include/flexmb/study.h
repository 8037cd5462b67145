/*
 * Design studies (format: flexmb-study, docs/file_formats.md "Studies"): a base scenario and
 * parameters (grid, zip, random design) expanded into cases, each a scenario with --set
 * overrides and a deterministic id; the cases run as worker processes (each the `flexmb run`
 * of its case), their summary metrics gathered into DIR/summary.csv; resume, shards, merge,
 * and a one-parameter optimization by bracketing and bisection.
 */
#ifndef FLEXMB_STUDY_H
#define FLEXMB_STUDY_H

#include <signal.h>

#include "flexmb/capture.h"
#include "flexmb/flexmb.h"
#include "flexmb/mission.h"
#include "flexmb/run.h" /* fmb_run_options, fmb_overrides and fmb_load_options (files.h) */

#ifdef __cplusplus
extern "C" {
#endif

#define FMB_STUDY_PATH 128 /* the longest parameter path */
#define FMB_STUDY_TEXT 64  /* the longest parameter value */
#define FMB_STUDY_ID 24

typedef enum { FMB_KEEP_SUMMARY = 0, FMB_KEEP_CSV, FMB_KEEP_ALL } fmb_study_keep;

/* A constraint of an optimization: metric <= max (has_max) and metric >= min (has_min). */
typedef struct fmb_study_constraint {
  char metric[FMB_STUDY_PATH];
  int has_min, has_max;
  double min, max;
} fmb_study_constraint;

typedef struct fmb_study_optimize {
  int enabled;
  char parameter[FMB_STUDY_PATH];
  int largest;      /* 0: the smallest value meeting the constraints, 1: the largest */
  double lo, hi;    /* the search range */
  double tolerance; /* stop when the bracket is narrower */
  int n_constraints;
  fmb_study_constraint *constraints;
} fmb_study_optimize;

typedef struct fmb_study {
  char file[FMB_PATH_MAX];
  char scenario[FMB_PATH_MAX]; /* resolved relative to the study file */
  fmb_study_keep keep;
  int n_fixed; /* set: the overrides of every case */
  char (*fixed_path)[FMB_STUDY_PATH];
  char (*fixed_value)[FMB_STUDY_TEXT];
  int n_params; /* the parameters, in the order written (grid, zip, random) */
  char (*params)[FMB_STUDY_PATH];
  int n_cases;
  char (*values)[FMB_STUDY_TEXT]; /* [n_cases * n_params], case-major */
  fmb_study_optimize optimize;
} fmb_study;

FMB_API fmb_study *fmb_study_load(const char *path, fmb_error *err);
FMB_API void fmb_study_free(fmb_study *st);
/* The id of case i ("c0007"; the width fits the number of cases). */
FMB_API void fmb_study_case_id(const fmb_study *st, int i, char *id, size_t n);

/* The lock of a sweep's output directory (study_lock.c): DIR judged and made as every
 * command's output folder (a directory or nothing, with its parents: a symbolic link, another
 * file or one of the study's files is bad input; a folder that cannot be made an I/O error
 * with errno's text), then DIR/.lock locked (flock, exclusive) for as long as the handle
 * lives. Another process holding it: refused at once (FMB_ERR_INPUT, naming the lock and its
 * holder's pid). The kernel releases the lock when the process ends, however it ends; the
 * processes a sweep forks do not hold it. st may be NULL (a merge: no inputs to protect).
 * NULL with err on failure. */
typedef struct fmb_study_lock fmb_study_lock;
FMB_API fmb_study_lock *fmb_study_lock_take(const fmb_study *st, const char *dir, fmb_error *err);
FMB_API void fmb_study_lock_release(fmb_study_lock *lock);

/* How the cases run. */
typedef struct fmb_study_exec {
  const char *exe;     /* the flexmb executable each case runs ("EXE run SCENARIO --set ...") */
  const char *dir;     /* the output directory */
  int workers;         /* worker processes at once (>= 1) */
  int resume;          /* 1: keep the cases DIR holds results of; 0: DIR must hold no sweep */
  int shard, n_shards; /* run the cases with index % n_shards == shard (0-based) */
  int progress;        /* 1: a progress line on stderr */
  int prepare;         /* 1: create DIR and its case list (0: another process did) */
  volatile sig_atomic_t *stop; /* set by a signal: no new case starts */
  /* The command a worker runs in itself, without exec: argv is {"run", SCENARIO, "-q", ...,
   * NULL}, the return value the case's exit code; it must leave nothing of a case to the
   * next (the worker is kept and runs case after case; a case that crashes takes its worker,
   * and a new one runs the next case). share is the sweep's modal share (fmb_load_options),
   * holding the modal files of the study's scenario read once before the workers were
   * forked: a case's loads given it parse none of them again. NULL: a fork and exec of
   * "EXE run ..." per case. The flexmb executable passes its own `flexmb run`: no program
   * start per case, no parse of the modal files the sweep read. */
  int (*run)(int argc, char **argv, fmb_modal_share *share);
  /* 1: other processes run the cases of the same DIR at the same time (the ranks of mpirun):
   * each process takes the next case nobody has claimed (DIR/cases/ID/claim, created
   * exclusively), so that every case runs once and a faster process runs more of them. The
   * claims of cases with no result are cleared when DIR is prepared for a resume. */
  int share_cases;
  /* DIR's lock, taken by the caller (fmb_study_lock_take) to hold it beyond one call (the
   * rank that prepares DIR under mpirun, from fmb_study_prepare to the summary). NULL:
   * fmb_study_prepare and fmb_study_run with prepare 1 take it for their own time; with
   * prepare 0 (a rank joining another's sweep) none is taken. */
  fmb_study_lock *lock;
} fmb_study_exec;

/* Run the study's cases (or its optimization) into ex->dir: DIR/cases.tsv (every case and its
 * parameters), DIR/cases/ID/result.tsv per finished case, then DIR/summary.csv (unless
 * write_summary is 0: the caller writes it after the other ranks, fmb_study_summarize). A
 * failing case is recorded in its row; *n_failed counts them. FMB_ERR_INTERRUPTED when
 * stopped. */
FMB_API fmb_status fmb_study_run(const fmb_study *st, const fmb_study_exec *ex, int write_summary,
                                 int *n_failed, fmb_error *err);
/* Only the first step of fmb_study_run: DIR and its case list (the refusals of a DIR that
 * holds another sweep, or, without resume, any sweep). */
FMB_API fmb_status fmb_study_prepare(const fmb_study *st, const fmb_study_exec *ex, fmb_error *err);
/* DIR/summary.csv of a study run with write_summary 0, once every rank's cases are done: all
 * the cases' rows, or, with shards, those of this shard (--shard I/N combined with mpirun). */
FMB_API fmb_status fmb_study_finish(const fmb_study *st, const fmb_study_exec *ex, fmb_error *err);
/* DIR/summary.csv from the results in dirs[0..n_dirs-1] (shards of one study: the same
 * cases.tsv); out is the directory written (one of dirs, or a new one holding the merge). A
 * case found in no directory is an error. */
FMB_API fmb_status fmb_study_summarize(const char *out, const char *const *dirs, int n_dirs,
                                       fmb_error *err);

/* ------------------------------------------------------------------------------------------
 * Any scenario file, run by what it is
 * ---------------------------------------------------------------------------------------- */

/* A scenario file loaded to be run as its format says (fmb_file_kind): a capture scenario by
 * fmb_capture_run, a scenario with a mission by fmb_mission_run, any other by
 * fmb_run_scenario. fmb_run_file_load reads it (what its loader finds doubtful in warnings),
 * fmb_run_file_exec runs it (a mission's plan, its mission: section, read first) and leaves
 * the figures in report and, for a mission or a capture, the fuller record beside it. */
typedef struct fmb_loaded_run {
  fmb_file_format kind;          /* FMB_FILE_SCENARIO or FMB_FILE_CAPTURE */
  const char *what;              /* "run", "mission" or "capture" */
  fmb_scenario *scenario;        /* a plain run's or a mission's scenario (owned), else NULL */
  fmb_capture_scenario *capture; /* a capture's (owned), else NULL */
  int n_warnings;                /* the loader's doubts, each located like an error */
  const fmb_error *warnings;     /* [n_warnings] (status FMB_OK), owned by the scenario */
  fmb_mission *mission;          /* a mission's plan (owned), read by fmb_run_file_exec */
  fmb_run_report *report;        /* the run's figures after fmb_run_file_exec (zeroed before) */
  fmb_mission_summary *mission_summary;   /* a mission's (report points into it), else NULL */
  fmb_capture_run_report *capture_report; /* a capture's (report points into it), else NULL */
} fmb_loaded_run;

/* Load the scenario file at path with the load options opt (NULL: the defaults), and check
 * that each of opt's overrides went into a file (fmb_overrides_check_used). as:
 * FMB_FILE_UNKNOWN reads it as its format: line says (a capture scenario, else a scenario);
 * FMB_FILE_SCENARIO or FMB_FILE_CAPTURE by that loader whatever the file says (a command
 * that takes one kind). NULL on failure, err filled (not re-located at an override:
 * fmb_overrides_locate does that). */
FMB_API fmb_loaded_run *fmb_run_file_load(const char *path, fmb_file_format as,
                                          const fmb_load_options *opt, fmb_error *err);
/* Run what lr holds with the run options opt (NULL: the defaults), writing csv (NULL: none)
 * and its summary JSON as fmb_run_scenario does; lr's report is filled in every case (a
 * failed run's figures too), err on failure (not re-located at an override). */
FMB_API fmb_status fmb_run_file_exec(fmb_loaded_run *lr, const fmb_run_options *opt,
                                     const char *csv, fmb_error *err);
FMB_API void fmb_loaded_run_free(fmb_loaded_run *lr);
/* fmb_run_file_load and fmb_run_file_exec together, with the overrides o (NULL: none); a
 * failure is then located at the override it names (fmb_overrides_locate). *ran (ran may be
 * NULL): "run", "mission" or "capture" once the file is loaded, "" before. */
FMB_API fmb_status fmb_run_file(const char *path, const fmb_run_options *opt, fmb_overrides *o,
                                const char *csv, const char **ran, fmb_error *err);

#ifdef __cplusplus
}
#endif
#endif /* FLEXMB_STUDY_H */
