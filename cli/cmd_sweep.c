/* flexmb sweep STUDY.yaml -o DIR [-j N] [--resume] [--shard i/n] [-q];
 * flexmb sweep --merge DIR... -o OUT. Under mpirun (built with MPI) the ranks share the
 * cases (of the shard, with --shard), each taking the next one nobody has claimed; rank 0
 * locks DIR for the whole sweep and writes the summary. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "flexmb/files.h"
#include "flexmb/study.h"

#ifdef FLEXMB_HAVE_MPI
#include <mpi.h>
#endif

static void sweep_usage(FILE *fp) {
  fprintf(fp, "usage: flexmb sweep STUDY.yaml -o DIR [-j N] [--resume] [--shard I/N] [-q]\n"
              "       flexmb sweep --merge DIR... -o OUT\n"
              "       mpirun -np K flexmb sweep STUDY.yaml -o DIR\n"
              "\n"
              "Runs the cases of a study (format: flexmb-study, docs/file_formats.md): each case\n"
              "is `flexmb run` of the study's scenario with the case's --set overrides, in a\n"
              "worker process apart from the sweep (kept for the next case; a case that\n"
              "crashes takes only its worker, and is reported). Under mpirun each rank takes\n"
              "the next case no rank has claimed. DIR/summary.csv has one row per case: case,\n"
              "status (ok, bad input, numerical failure, ...), one column per parameter, the\n"
              "run's summary metrics named by their key path in the summary JSON\n"
              "(max_tip_deflection_m.tip2_y, ...), and the message of a failed case.\n"
              "DIR/cases.tsv lists the cases; each finished case leaves DIR/cases/ID/result.tsv\n"
              "(keep: csv|all keeps its CSV, its summary JSON, its log). A study with\n"
              "optimize: writes DIR/optimize.json.\n"
              "\n"
              "options:\n"
              "  -o, --output DIR   the output directory: a directory or nothing (never a\n"
              "                     symbolic link), holding no other sweep; locked while the\n"
              "                     sweep runs (DIR/.lock: a second sweep into DIR is refused)\n"
              "  -j, --jobs N       worker processes at once (default: the cores; 1 per rank\n"
              "                     under mpirun)\n"
              "  --resume           continue an interrupted sweep in DIR: the finished cases\n"
              "                     are kept, the others run\n"
              "  --shard I/N        run only the cases with index %% N == I - 1 (job arrays;\n"
              "                     under mpirun the ranks share the shard's cases); join the\n"
              "                     shards' directories with --merge\n"
              "  --merge DIR...     write OUT/summary.csv from the shards' directories\n"
              "  -q, --quiet        no progress line on stderr\n"
              "\n"
              "exit codes: 0 every case ok, 1 some cases failed (their rows say why), 2 bad\n"
              "input (the study, DIR, another sweep holding DIR), 4 I/O error (a study file or\n"
              "scenario that cannot be read, DIR that cannot be made), 130/143 interrupted by\n"
              "SIGINT/SIGTERM (--resume continues)\n");
}

static volatile sig_atomic_t stop_flag;
static void on_signal(int sig) {
  stop_flag = sig;
}

typedef struct sweep_args {
  const char *study, *out;
  int jobs, resume, quiet, help, shard, n_shards, merge, n_dirs;
  const char **dirs;
} sweep_args;

enum { S_OUT = 1, S_JOBS, S_SHARD };
static const fmb_cli_opt sweep_opts[] = {
    {"--help", "-h", FMB_CLI_FLAG},   {"--output", "-o", S_OUT},  {"--jobs", "-j", S_JOBS},
    {"--resume", NULL, FMB_CLI_FLAG}, {"--shard", NULL, S_SHARD}, {"--merge", NULL, FMB_CLI_FLAG},
    {"--quiet", "-q", FMB_CLI_FLAG},
};
#define N_SWEEP_OPTS (int)(sizeof sweep_opts / sizeof sweep_opts[0])

static int take_option(sweep_args *a, int k, const char *v) {
  const char *name = sweep_opts[k].name;
  if (!strcmp(name, "--help"))
    a->help = 1;
  else if (!strcmp(name, "--resume"))
    a->resume = 1;
  else if (!strcmp(name, "--merge"))
    a->merge = 1;
  else if (!strcmp(name, "--quiet"))
    a->quiet = 1;
  else if (!strcmp(name, "--output"))
    a->out = v;
  else if (!strcmp(name, "--jobs")) {
    if (!fmb_cli_parse_int(v, 1, 4096, &a->jobs))
      return fmb_cli_bad_value("sweep", name, "a whole number from 1 to 4096", v);
  } else {
    char i[16], n[16];
    const char *slash = strchr(v, '/');
    if (!slash || slash - v >= 15 || strlen(slash + 1) >= 15)
      return fmb_cli_bad_value("sweep", name, "I/N with 1 <= I <= N", v);
    snprintf(i, sizeof i, "%.*s", (int)(slash - v), v);
    snprintf(n, sizeof n, "%s", slash + 1);
    if (!fmb_cli_parse_int(n, 1, 1000000, &a->n_shards) ||
        !fmb_cli_parse_int(i, 1, a->n_shards, &a->shard))
      return fmb_cli_bad_value("sweep", name, "I/N with 1 <= I <= N", v);
  }
  return -1;
}

static int parse_args(int argc, char **argv, sweep_args *a) {
  memset(a, 0, sizeof *a);
  a->shard = a->n_shards = 1;
  if (!(a->dirs = calloc((size_t)argc, sizeof *a->dirs)))
    return fmb_cli_nomem("sweep", "arguments");
  for (int i = 1; i < argc; i++) {
    int k;
    const char *v;
    int rc = fmb_cli_next_arg("sweep", sweep_opts, N_SWEEP_OPTS, argc, argv, &i, &k, &v);
    if (rc)
      return rc;
    if (k >= 0 && (rc = take_option(a, k, v)) >= 0)
      return rc;
    if (k < 0)
      a->dirs[a->n_dirs++] = v;
  }
  if (a->help)
    return 0;
  if (!a->out) {
    fprintf(stderr, "flexmb sweep: no output directory given: add -o DIR\n");
    return 2;
  }
  if (!a->merge && a->n_dirs != 1) {
    fprintf(stderr, "flexmb sweep: give one study file (flexmb sweep STUDY.yaml -o DIR)\n");
    return 2;
  }
  if (a->merge && a->n_dirs < 1) {
    fprintf(stderr, "flexmb sweep: --merge needs the shards' directories\n");
    return 2;
  }
  a->study = a->dirs[0];
  return 0;
}

/* This process's rank and the number of ranks (0 and 1 outside mpirun). */
static void mpi_start(int *argc, char ***argv, int *rank, int *size) {
  *rank = 0, *size = 1;
#ifdef FLEXMB_HAVE_MPI
  if (getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK")) {
    /* The ranks exchange two integers (the cases are shared through DIR): Open MPI's ob1
     * messaging layer does that and starts in 0.05 s, where probing for UCX takes 0.25 s. A
     * choice of the user's (OMPI_MCA_pml) stands. */
    setenv("OMPI_MCA_pml", "ob1", 0);
    MPI_Init(argc, argv);
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
  }
#else
  (void)argc, (void)argv;
#endif
}

/* The number of processes mpirun started (1 outside mpirun): a flexmb built without MPI must
 * not run the whole study once per rank. */
static int mpi_launched_size(void) {
  return fmb_cli_mpi_launched_size();
}

/* The largest value (sum 0) or the sum (sum 1) of v over the ranks; every rank gets it. */
static int mpi_allreduce(int size, int v, int sum) {
#ifdef FLEXMB_HAVE_MPI
  if (size > 1) {
    int all = v;
    MPI_Allreduce(&v, &all, 1, MPI_INT, sum ? MPI_SUM : MPI_MAX, MPI_COMM_WORLD);
    return all;
  }
#endif
  (void)size, (void)sum;
  return v;
}

/* The largest exit code over the ranks (after every rank's cases are done). */
static int mpi_join(int size, int code) {
  return mpi_allreduce(size, code, 0);
}

static void mpi_barrier(int size) {
#ifdef FLEXMB_HAVE_MPI
  if (size > 1)
    MPI_Barrier(MPI_COMM_WORLD);
#endif
  (void)size;
}

static int mpi_end(int size, int code) {
#ifdef FLEXMB_HAVE_MPI
  int on = 0;
  MPI_Initialized(&on);
  if (on)
    MPI_Finalize();
#endif
  (void)size;
  return code;
}

static int report(fmb_status st, const fmb_error *err) {
  return st ? fmb_cli_report(err) : 0;
}

/* The cases of this rank (all of them outside mpirun, or of --shard). */
static int run_study(const sweep_args *a, int rank, int size) {
  fmb_error err;
  fmb_error_clear(&err);
  fmb_file_info info;
  fmb_file_kind(a->study, &info);
  int wrong = fmb_cli_file_expect("sweep", a->study, &info, FMB_FILE_STUDY, NULL);
  if (wrong)
    return mpi_join(size, wrong);
  fmb_study *st = fmb_study_load(a->study, &err);
  if (!st)
    return mpi_join(size, fmb_cli_report(&err));
  static char exe[FMB_PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  exe[n > 0 ? n : 0] = '\0';
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  fmb_study_exec ex = {exe,
                       a->out,
                       a->jobs     ? a->jobs
                       : size > 1  ? 1
                       : cores > 0 ? (int)cores
                                   : 1,
                       a->resume,
                       a->shard - 1, /* under mpirun the ranks share this shard's cases */
                       a->n_shards,
                       !a->quiet && rank == 0,
                       rank == 0,
                       &stop_flag,
                       fmb_cli_run_shared, /* the sweep's modal share to each case */
                       size > 1,
                       NULL};
  if (st->optimize.enabled && a->n_shards > 1) { /* its rounds depend on one another */
    fprintf(stderr,
            "flexmb sweep: --shard %d/%d: %s is an optimization, whose rounds depend "
            "on one another's results: it cannot be split into shards; run it whole "
            "(-j N, or mpirun)\n",
            a->shard, a->n_shards, a->study);
    fmb_study_free(st);
    return mpi_join(size, 2);
  }
  int failed = 0, code = 0;
  fmb_status s = FMB_OK;
  if (size > 1) { /* rank 0 locks DIR, makes it and its case list, then the ranks take the
                   * cases; rank 0 holds the lock until the summary is written */
    fmb_study_lock *lock = rank == 0 ? fmb_study_lock_take(st, a->out, &err) : NULL;
    int ready = rank == 0 && !lock ? fmb_cli_report(&err) : 0;
    ex.lock = lock;
    if (!ready && rank == 0)
      ready = report(fmb_study_prepare(st, &ex, &err), &err);
    if ((ready = mpi_join(size, ready)) != 0) {
      fmb_study_lock_release(lock);
      fmb_study_free(st);
      return ready;
    }
    ex.prepare = 0;
    if (!st->optimize.enabled || rank == 0)
      s = fmb_study_run(st, &ex, 0, &failed, &err);
    int failed_here = failed;
    failed = mpi_allreduce(size, failed_here, 1);
    code = mpi_join(size, s ? fmb_cli_report(&err) : failed_here ? 1 : 0);
    if (code < 2 && rank == 0 && !st->optimize.enabled) {
      int written = report(fmb_study_finish(st, &ex, &err), &err);
      code = written ? written : code;
    }
    mpi_barrier(size);
    fmb_study_lock_release(lock);
  } else {
    s = fmb_study_run(st, &ex, 1, &failed, &err);
    code = s ? fmb_cli_report(&err) : failed ? 1 : 0;
  }
  if (rank == 0 && code < 2)
    fprintf(stderr, "flexmb sweep: %d case%s, %d failed; summary -> %s/summary.csv%s\n",
            st->optimize.enabled ? 0 : st->n_cases, st->n_cases == 1 ? "" : "s", failed, a->out,
            st->optimize.enabled ? ", answer -> optimize.json" : "");
  fmb_study_free(st);
  return code;
}

int fmb_cli_sweep(int argc, char **argv) {
  sweep_args a;
  int code = parse_args(argc, argv, &a);
  if (code || a.help) {
    if (a.help)
      sweep_usage(stdout);
    free(a.dirs);
    return code;
  }
  if (a.merge && mpi_launched_size() > 1) {
    fprintf(stderr,
            "flexmb sweep: --merge started as one of %d MPI processes: a merge is one "
            "process; run it without mpirun\n",
            mpi_launched_size());
    free(a.dirs);
    return 2;
  }
  if (a.merge) { /* an OUT there locked as a sweep's DIR: never one a sweep is running in (a
                  * new one is left to the merge to make, or not, when the shards fail) */
    fmb_error err;
    fmb_error_clear(&err);
    struct stat sb;
    int there = lstat(a.out, &sb) == 0;
    fmb_study_lock *lock = there ? fmb_study_lock_take(NULL, a.out, &err) : NULL;
    code = there && !lock ? fmb_cli_report(&err)
                          : report(fmb_study_summarize(a.out, a.dirs, a.n_dirs, &err), &err);
    fmb_study_lock_release(lock);
    free(a.dirs);
    return code;
  }
  struct sigaction sa, old_int, old_term;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  int rank, size;
  mpi_start(&argc, &argv, &rank, &size);
  if (size == 1 && mpi_launched_size() > 1) {
#ifdef FLEXMB_HAVE_MPI
    const char *why = "MPI started this process alone (a mismatched mpirun?)";
#else
    const char *why = "this flexmb was built without MPI (install libopenmpi-dev and rebuild)";
#endif
    fprintf(stderr,
            "flexmb sweep: started as one of %d MPI processes, but %s: every process would run "
            "the whole study; run it without mpirun, with -j N worker processes\n",
            mpi_launched_size(), why);
    code = 2;
  } else {
    code = run_study(&a, rank, size);
  }
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  free(a.dirs);
  return mpi_end(size, code);
}
