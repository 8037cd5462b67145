/* The processes that run a study's cases. Each case is the `flexmb run` of its scenario with
 * its overrides, in a process apart from the sweep, so that a case runs exactly as the single
 * run does (the same code, the same bits) and a case that crashes, aborts or runs out of
 * memory takes only itself down. Two ways:
 *
 * - with ex->run (the flexmb executable's own `flexmb run`): at most ex->workers worker
 *   processes, forked from the sweep once and kept; each runs the cases it is sent one after
 *   another, in itself. A worker that dies (a crash of its case) is replaced for the next
 *   case. Kept workers spare every case the start of a process: on a virtual machine where
 *   a page fault costs 10 us, the ~400 pages a fresh process touches again cost 5 ms a case.
 * - without: one fork and exec of ex->exe per case.
 *
 * A job index goes to a worker over its socket, the case's exit code comes back; the case's
 * stdout and stderr go to its log. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "study/study_internal.h"

#define MAX_ARGS 512

/* A case's command line: its arguments and the text of its options. */
typedef struct case_cmd {
  char *argv[2 * MAX_ARGS + 12];
  char sets[MAX_ARGS][FMB_STUDY_PATH + FMB_STUDY_TEXT + 2];
  char out[FMB_PATH_MAX], js[FMB_PATH_MAX];
} case_cmd;

typedef struct slot {
  pid_t pid; /* the worker (kept workers) or the case's process; 0: none */
  int fd;    /* the worker's socket (kept workers), else -1 */
  int job;   /* the job it runs, -1: idle */
} slot;

struct fmbi_study_launcher {
  const fmb_study *st;
  const fmb_study_exec *ex;
  fmb_modal_share *share; /* the sweep's, for the cases of kept workers (NULL: none) */
  const fmbi_study_job *jobs;
  int n_jobs;
  int n;
  slot *s;           /* [n] */
  struct pollfd *pf; /* [n] */
  case_cmd *cmd;     /* the command of the case a child process runs */
};

/* The case's command: "EXE run SCENARIO -q -o OUT.csv --set ..." into l->cmd (one case per
 * process at a time: the child's copy of it). A study that keeps only the summaries runs its
 * cases with --no-output --summary-json OUT.summary.json: the same summary (every row's
 * bookkeeping is done without the CSV) without writing and deleting a CSV per case. Returns
 * argc. */
static int case_argv(const fmbi_study_launcher *l, int i, const char *cdir) {
  char **argv = l->cmd->argv, (*sets)[FMB_STUDY_PATH + FMB_STUDY_TEXT + 2] = l->cmd->sets;
  char *out = l->cmd->out, *js = l->cmd->js;
  const fmbi_study_job *j = &l->jobs[i];
  fmbi_study_path(out, FMB_PATH_MAX, cdir, "out.csv", NULL);
  fmbi_study_path(js, FMB_PATH_MAX, cdir, "out.summary.json", NULL);
  int a = 0;
  argv[a++] = (char *)l->ex->exe, argv[a++] = "run", argv[a++] = (char *)l->st->scenario;
  argv[a++] = "-q";
  if (l->st->keep == FMB_KEEP_SUMMARY)
    argv[a++] = "--no-output", argv[a++] = "--summary-json", argv[a++] = js;
  else
    argv[a++] = "-o", argv[a++] = out;
  for (int k = 0; k < j->n && k < MAX_ARGS; k++) {
    snprintf(sets[k], sizeof sets[k], "%s=%s", j->path[k], j->value[k]);
    argv[a++] = "--set", argv[a++] = sets[k];
  }
  argv[a] = NULL;
  return a;
}

/* stdout and stderr to the case's log (flushed first: nothing of the last case goes there). */
static void to_log(const char *cdir) {
  char log[FMB_PATH_MAX];
  fmbi_study_path(log, sizeof log, cdir, "log.txt", NULL);
  fflush(NULL);
  int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (fd >= 0) {
    dup2(fd, 1), dup2(fd, 2);
    close(fd);
  }
}

/* A new process of the sweep: dies with it, does not hold DIR's lock (the sweep alone holds
 * it: a sweep killed releases it at once), and takes the default signal handlers (the case
 * installs its own), not the sweep's nor MPI's. */
static void child_start(const fmbi_study_launcher *l, pid_t sweep) {
  prctl(PR_SET_PDEATHSIG, SIGKILL); /* a killed sweep leaves no case running */
  if (getppid() != sweep)           /* killed before that: no case may run beside a resume */
    _exit(130);
  fmbi_study_lock_close_inherited(l->ex->lock);
  static const int sigs[] = {SIGINT, SIGTERM, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGPIPE};
  for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
    signal(sigs[i], SIG_DFL);
}

/* The case directory of job i. */
static void job_dir(const fmbi_study_launcher *l, int i, char *cdir, size_t n) {
  char cases[FMB_PATH_MAX];
  fmbi_study_path(cases, sizeof cases, l->ex->dir, "cases", NULL);
  fmbi_study_path(cdir, n, cases, l->jobs[i].id, NULL);
}

/* A kept worker: job indices in, exit codes out, until the sweep closes its socket. */
static void worker_main(const fmbi_study_launcher *l, int fd) {
  char **argv = l->cmd->argv;
  int i;
  while (recv(fd, &i, sizeof i, MSG_WAITALL) == (ssize_t)sizeof i && i >= 0 && i < l->n_jobs) {
    char cdir[FMB_PATH_MAX];
    job_dir(l, i, cdir, sizeof cdir);
    to_log(cdir);
    int argc = case_argv(l, i, cdir);
    int code = l->ex->run(argc - 1, argv + 1, l->share);
    fflush(NULL);
    if (send(fd, &code, sizeof code, MSG_NOSIGNAL) != (ssize_t)sizeof code)
      break;
  }
  _exit(0); /* nothing of the sweep's process (its exit handlers, MPI) runs here */
}

/* Start a kept worker in slot k; 0 on success. */
static int worker_spawn(fmbi_study_launcher *l, int k) {
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0)
    return -1;
  fflush(NULL);
  pid_t self = getpid(), pid = fork();
  if (pid == 0) {
    child_start(l, self);
    for (int o = 0; o < l->n; o++) /* the other workers' sockets are not this one's */
      if (l->s[o].fd >= 0)
        close(l->s[o].fd);
    close(sv[0]);
    worker_main(l, sv[1]);
  }
  close(sv[1]);
  if (pid < 0) {
    close(sv[0]);
    return -1;
  }
  l->s[k].pid = pid, l->s[k].fd = sv[0], l->s[k].job = -1;
  return 0;
}

/* A slot's worker gone: its socket closed, its process waited for; its wait status. */
static int worker_reap(slot *s) {
  int ws = 0;
  if (s->fd >= 0)
    close(s->fd);
  if (s->pid > 0)
    while (waitpid(s->pid, &ws, 0) < 0 && errno == EINTR)
      ;
  s->pid = 0, s->fd = -1;
  return ws;
}

fmbi_study_launcher *fmbi_study_launcher_new(const fmb_study *st, const fmb_study_exec *ex,
                                             fmb_modal_share *share, const fmbi_study_job *jobs,
                                             int n_jobs) {
  fmbi_study_launcher *l = calloc(1, sizeof *l);
  int n = ex->workers > 0 ? ex->workers : 1;
  if (!l || !(l->s = calloc((size_t)n, sizeof *l->s)) ||
      !(l->pf = calloc((size_t)n, sizeof *l->pf)) || !(l->cmd = calloc(1, sizeof *l->cmd))) {
    if (l)
      free(l->s), free(l->pf);
    return free(l), NULL;
  }
  l->st = st, l->ex = ex, l->share = share, l->jobs = jobs, l->n_jobs = n_jobs, l->n = n;
  for (int k = 0; k < n; k++)
    l->s[k].fd = -1, l->s[k].job = -1;
  return l;
}

/* One fork and exec per case. */
static int launch_exec(fmbi_study_launcher *l, int k, int i) {
  char cdir[FMB_PATH_MAX];
  job_dir(l, i, cdir, sizeof cdir);
  fflush(NULL);
  pid_t self = getpid(), pid = fork();
  if (pid == 0) {
    child_start(l, self);
    to_log(cdir);
    case_argv(l, i, cdir);
    /* the case is one process, not one of mpirun's ranks (flexmb run refuses to be) */
    static const char *const mpi_sizes[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE",
                                            "MPI_LOCALNRANKS"};
    for (size_t k = 0; k < sizeof mpi_sizes / sizeof mpi_sizes[0]; k++)
      unsetenv(mpi_sizes[k]);
    execv(l->ex->exe, l->cmd->argv);
    fprintf(stderr, "flexmb: cannot run '%s': %s\n", l->ex->exe, strerror(errno));
    _exit(4);
  }
  if (pid < 0)
    return -1;
  l->s[k].pid = pid, l->s[k].job = i;
  return 0;
}

int fmbi_study_launch(fmbi_study_launcher *l, int i) {
  int k = 0;
  while (k < l->n && l->s[k].job >= 0)
    k++;
  if (k == l->n)
    return errno = EBUSY, -1;
  if (!l->ex->run)
    return launch_exec(l, k, i);
  for (int tries = 0; tries < 2; tries++) { /* a worker found dead while idle: a new one */
    if (l->s[k].pid == 0 && worker_spawn(l, k) != 0)
      return -1;
    if (send(l->s[k].fd, &i, sizeof i, MSG_NOSIGNAL) == (ssize_t)sizeof i) {
      l->s[k].job = i;
      return 0;
    }
    worker_reap(&l->s[k]);
  }
  return -1;
}

/* Kept workers: poll their sockets; an exit code read is the case's, a socket closed is a
 * worker dead (its wait status is the case's). */
static int wait_workers(fmbi_study_launcher *l, int *job, int *ws) {
  struct pollfd *pf = l->pf;
  int busy = 0;
  for (int k = 0; k < l->n; k++)
    pf[k].fd = l->s[k].job >= 0 ? l->s[k].fd : -1, pf[k].events = POLLIN, pf[k].revents = 0,
    busy += l->s[k].job >= 0;
  if (!busy)
    return -1;
  if (poll(pf, (nfds_t)l->n, -1) < 0)
    return 0; /* a signal: the caller looks at its stop flag */
  for (int k = 0; k < l->n; k++) {
    if (!pf[k].revents)
      continue;
    int code;
    *job = l->s[k].job;
    l->s[k].job = -1;
    if (recv(l->s[k].fd, &code, sizeof code, MSG_WAITALL) == (ssize_t)sizeof code) {
      *ws = W_EXITCODE(code & 0xff, 0);
      return 1;
    }
    *ws = worker_reap(&l->s[k]); /* the case killed its worker: the worker's end is its own */
    if (WIFEXITED(*ws) && WEXITSTATUS(*ws) == 0)
      *ws = W_EXITCODE(1, 0); /* ended without a word (never by a case): no result */
    return 1;
  }
  return 0;
}

/* One fork per case: wait for any of them. */
static int wait_cases(fmbi_study_launcher *l, int *job, int *ws) {
  int busy = 0;
  for (int k = 0; k < l->n; k++)
    busy += l->s[k].job >= 0;
  if (!busy)
    return -1;
  pid_t pid = waitpid(-1, ws, 0);
  for (int k = 0; pid > 0 && k < l->n; k++)
    if (l->s[k].pid == pid && l->s[k].job >= 0) {
      *job = l->s[k].job;
      l->s[k].pid = 0, l->s[k].job = -1;
      return 1;
    }
  return 0; /* a signal, or a process not ours */
}

int fmbi_study_launcher_wait(fmbi_study_launcher *l, int *job, int *ws) {
  return l->ex->run ? wait_workers(l, job, ws) : wait_cases(l, job, ws);
}

void fmbi_study_launcher_stop(fmbi_study_launcher *l) {
  for (int k = 0; k < l->n; k++)
    if (l->s[k].job >= 0 && l->s[k].pid > 0)
      kill(l->s[k].pid, SIGTERM);
}

void fmbi_study_launcher_free(fmbi_study_launcher *l) {
  if (!l)
    return;
  fmbi_study_launcher_stop(l); /* a case still running (an error of the sweep's) ends */
  for (int k = 0; k < l->n; k++)
    if (l->ex->run && l->s[k].pid > 0)
      worker_reap(&l->s[k]); /* its socket closed: the worker ends */
  free(l->s);
  free(l->pf);
  free(l->cmd);
  free(l);
}
