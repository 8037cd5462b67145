/* The cases of a study run: which case starts next (a resumed one skipped, one another rank
 * claimed left to it), at most ex->workers at once in the processes of study_workers.c, and
 * each finished case's DIR/cases/ID/result.tsv written at once (aside, then renamed), so
 * that an interrupted sweep resumes without redoing or losing a case. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "study/study_internal.h"
#include "util/clock.h"
#include "util/errors.h"

/* The status of an exit code (NULL: interrupted, no result). */
static const char *status_of(int ws, char *buf, size_t n) {
  if (WIFSIGNALED(ws)) {
    int sig = WTERMSIG(ws);
    if (sig == SIGINT || sig == SIGTERM || sig == SIGKILL)
      return NULL;
    snprintf(buf, n, "crashed (signal %d)", sig);
    return buf;
  }
  int code = WEXITSTATUS(ws);
  static const char *const names[] = {"ok",       "error",        "bad input", "numerical failure",
                                      "io error", "out of memory"};
  if (code == 130 || code == 143)
    return NULL;
  if (code >= 0 && code <= 5)
    return names[code];
  snprintf(buf, n, "error (exit %d)", code);
  return buf;
}

/* The last error line of the case's log ("flexmb: ..." other than a warning). */
static void last_error(const char *dir, const char *cdir, char *msg, size_t n) {
  char path[FMB_PATH_MAX], line[1200];
  msg[0] = '\0';
  fmbi_study_path(path, sizeof path, cdir, "log.txt", NULL);
  FILE *fp = fopen(path, "r");
  while (fp && fgets(line, sizeof line, fp)) {
    line[strcspn(line, "\r\n")] = '\0';
    if (!strncmp(line, "flexmb: ", 8) && strncmp(line, "flexmb: warning", 15))
      snprintf(msg, n, "%.1000s", line + 8);
  }
  if (fp)
    fclose(fp);
  for (char *p = msg; *p; p++)
    if (*p == '\t')
      *p = ' ';
  /* the case's files named from DIR (cases/ID/...): the same text wherever DIR is */
  size_t dl = strlen(dir);
  for (char *p = strstr(msg, dir); p && dl > 0; p = strstr(p, dir))
    if (p[dl] == '/')
      memmove(p, p + dl + 1, strlen(p + dl + 1) + 1);
    else
      p += dl;
}

/* A finished case's result file; keep: decides what else stays. */
static int record(const fmb_study_exec *ex, fmb_study_keep keep, const char *cdir,
                  const char *status) {
  char js[FMB_PATH_MAX], res[FMB_PATH_MAX], tmp[FMB_PATH_MAX + 8], msg[1024] = "";
  fmbi_study_path(js, sizeof js, cdir, "out.summary.json", NULL);
  fmbi_study_path(res, sizeof res, cdir, "result.tsv", NULL);
  snprintf(tmp, sizeof tmp, "%s.tmp", res);
  fmbi_study_result r;
  memset(&r, 0, sizeof r);
  int ok = !strcmp(status, "ok");
  if (ok) {
    FILE *fp = fopen(js, "rb");
    char *text = NULL;
    size_t len = 0;
    if (fp) {
      FILE *m = open_memstream(&text, &len);
      int c;
      while (m && (c = fgetc(fp)) != EOF)
        fputc(c, m);
      if (m)
        fclose(m);
      fclose(fp);
    }
    if (!text || fmbi_study_flatten_json(text, &r) != 0)
      status = "error", snprintf(msg, sizeof msg, "the run's summary JSON cannot be read");
    free(text);
  } else {
    last_error(ex->dir, cdir, msg, sizeof msg);
  }
  FILE *fp = fopen(tmp, "w");
  if (!fp)
    return -1;
  fprintf(fp, "status\t%s\nmessage\t%s\n", status, msg);
  for (int m = 0; m < r.n; m++)
    fprintf(fp, "%s\t%s\n", r.key[m], r.val[m]);
  fmbi_study_result_free(&r);
  if (fclose(fp) != 0 || rename(tmp, res) != 0)
    return -1;
  static const char *const extra[] = {"out.csv", "out.summary.json", "out.csv.partial",
                                      "out.summary.json.partial", "log.txt"};
  for (int i = keep == FMB_KEEP_ALL ? 5 : keep == FMB_KEEP_CSV ? 4 : 0; i < 5; i++) {
    char p[FMB_PATH_MAX];
    fmbi_study_path(p, sizeof p, cdir, extra[i], NULL);
    remove(p);
  }
  return !strcmp(status, "ok") ? 0 : 1;
}

typedef struct pool {
  const fmb_study *st;
  const fmb_study_exec *ex;
  int total, done, failed, ran; /* ran: cases run (not resumed) so far */
  int elsewhere;                /* cases another process claimed (share_cases) */
  double t0;
  int case_signal; /* the signal that interrupted a case (SIGINT, SIGTERM), 0: none */
} pool;

/* 1 if this process may run the case: always, unless the processes share the cases and
 * another one has claimed it (the claim is a file created with O_EXCL: one creator wins). */
static int claim(const fmb_study_exec *ex, const char *cdir) {
  if (!ex->share_cases)
    return 1;
  char path[FMB_PATH_MAX];
  fmbi_study_path(path, sizeof path, cdir, "claim", NULL);
  int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0666);
  if (fd < 0)
    return 0;
  close(fd);
  return 1;
}

static void progress(const pool *p, int running) {
  if (!p->ex->progress)
    return;
  double el = fmb_now_s() - p->t0;
  int left = p->total - p->done - p->elsewhere;
  double eta = p->ran > 0 ? el / p->ran * left : 0; /* at the rate of the cases run so far */
  char others[64] = "";
  if (p->ex->share_cases) /* the other ranks' cases are theirs to report */
    snprintf(others, sizeof others, ", %d taken by other ranks", p->elsewhere);
  fprintf(stderr,
          "%ssweep: %d/%d cases done%s, %d failed, %d running, %.0f s elapsed, ETA %.0f s%s",
          isatty(2) ? "\r" : "", p->done, p->total, others, p->failed, running, el, eta,
          isatty(2) ? "" : "\n");
  fflush(stderr);
}

/* The case's directory, made; 0 on success. */
static int case_dir(const fmb_study_exec *ex, const char *id, char *cdir, size_t n) {
  char cases[FMB_PATH_MAX];
  fmbi_study_path(cases, sizeof cases, ex->dir, "cases", NULL);
  return fmbi_study_path(cdir, n, cases, id, NULL) && fmbi_study_mkdir(cases) == 0 &&
                 fmbi_study_mkdir(cdir) == 0
             ? 0
             : -1;
}

/* The end of job i (wait status ws) recorded. */
static void finished(pool *p, const fmbi_study_job *jobs, int i, int ws, int *interrupted) {
  char cdir[FMB_PATH_MAX], buf[64];
  case_dir(p->ex, jobs[i].id, cdir, sizeof cdir);
  const char *status = status_of(ws, buf, sizeof buf);
  if (!status) {
    *interrupted = 1;
    int sig = WIFSIGNALED(ws) ? WTERMSIG(ws) : WEXITSTATUS(ws) - 128;
    if (!p->case_signal && (sig == SIGINT || sig == SIGTERM))
      p->case_signal = sig;
    return;
  }
  int rc = record(p->ex, p->st->keep, cdir, status);
  p->done++, p->ran++;
  p->failed += rc != 0;
}

/* The next job to start from *next on: 1 with *i; 0 when none is left (a resumed one counted
 * done, one another process claimed counted elsewhere); -1 on a directory that cannot be
 * made. */
static int next_job(pool *p, const fmbi_study_job *jobs, int n, int *next, int *i, fmb_error *err) {
  while (*next < n) {
    int k = (*next)++;
    fmbi_study_result r;
    if (fmbi_study_result_read(p->ex->dir, jobs[k].id, &r)) { /* done before: resumed */
      if (p->ex->share_cases && !p->ex->lock)
        p->elsewhere++; /* counted by the process holding DIR's lock (rank 0), once */
      else
        p->done++, p->failed += strcmp(r.status, "ok") != 0;
      fmbi_study_result_free(&r);
      continue;
    }
    char cdir[FMB_PATH_MAX];
    errno = 0; /* a path too long sets none */
    if (case_dir(p->ex, jobs[k].id, cdir, sizeof cdir) != 0) {
      fmbi_errorf_errno(err, errno ? errno : EIO, cdir, NULL, "cannot create the case's directory");
      return -1;
    }
    if (!claim(p->ex, cdir)) {
      p->elsewhere++;
      continue;
    }
    *i = k;
    return 1;
  }
  return 0;
}

fmb_status fmbi_study_exec_jobs(const fmb_study *st, const fmb_study_exec *ex,
                                fmb_modal_share *share, const fmbi_study_job *jobs, int n,
                                int *n_failed, fmb_error *err) {
  pool p = {st, ex, n, 0, 0, 0, 0, fmb_now_s(), 0};
  fmbi_study_launcher *l = fmbi_study_launcher_new(st, ex, share, jobs, n);
  if (!l)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  int next = 0, running = 0, interrupted = 0, i, ws, got;
  fmb_status s = FMB_OK;
  while (!s && (next < n || running > 0)) {
    while (!s && running < ex->workers && !interrupted && !(ex->stop && *ex->stop) &&
           (got = next_job(&p, jobs, n, &next, &i, err)) != 0) {
      if (got < 0)
        s = err->status;
      else if (fmbi_study_launch(l, i) != 0)
        s = fmbi_errorf_errno(err, errno, NULL, NULL, "cannot start a worker");
      else
        running++;
    }
    if (running == 0)
      break;
    if ((got = fmbi_study_launcher_wait(l, &i, &ws)) > 0) {
      running--;
      finished(&p, jobs, i, ws, &interrupted);
    } else if (got < 0) {
      running = 0;
    }
    progress(&p, running);
    if (ex->stop && *ex->stop && !interrupted) /* a SIGTERM to the sweep: its cases stop too */
      fmbi_study_launcher_stop(l);
  }
  if (ex->progress && isatty(2))
    fprintf(stderr, "\n");
  fmbi_study_launcher_free(l);
  *n_failed = p.failed;
  if (!s && (interrupted || (ex->stop && *ex->stop) || p.done + p.elsewhere < n)) {
    s = fmb_errorf(err, FMB_ERR_INTERRUPTED, NULL, 0, NULL,
                   "sweep interrupted: %d of %d cases done (--resume completes it)", p.done, n);
    /* the sweep's own signal; else the one that ended its cases (a signal to the group) */
    if (err)
      err->signum = ex->stop && *ex->stop ? (int)*ex->stop : p.case_signal;
  }
  return s;
}
