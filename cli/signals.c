/* The running commands' signals: SIGINT and SIGTERM ask the run to stop at its next step (the
 * run core closes the .partial and says where it is), a second one stops at once; SIGXFSZ is
 * ignored so that writing past the file size limit is a write error with its cause. */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static volatile sig_atomic_t stop_signal = 0;

static void on_stop(int sig) {
  if (stop_signal) { /* asked twice: the default action */
    signal(sig, SIG_DFL);
    raise(sig);
  }
  stop_signal = sig;
}

/* A note before a run that will write more than 1 GB, so that it never starts silently. */
static void on_start(const fmb_run_report *rep, void *user) {
  (void)user;
  if (rep->csv_bytes_planned > 1e9)
    fprintf(stderr,
            "flexmb: note: this run writes about %.3g GB (%ld rows to %s); --every K or a "
            "scenario's columns: write less\n",
            rep->csv_bytes_planned / 1e9, rep->rows_planned, rep->out_path);
}

void fmb_cli_signals_install(fmb_run_options *ro) {
  stop_signal = 0; /* a sweep's kept worker runs case after case: none inherits a stop */
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  signal(SIGXFSZ, SIG_IGN);
  ro->stop = &stop_signal;
  ro->on_start = on_start;
}

void fmb_cli_signals_restore(void) {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
}
