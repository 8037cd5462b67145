/* flexmb command-line driver: subcommands. Each returns the process exit code:
 * 0 success, 2 bad input, 3 numerical failure (4 I/O, 5 out of memory). */
#ifndef FLEXMB_CLI_H
#define FLEXMB_CLI_H

#include "flexmb/flexmb.h"
#include "flexmb/run.h"

int fmb_cli_run(int argc, char **argv);
int fmb_cli_bench(int argc, char **argv);
int fmb_cli_eval(int argc, char **argv);
int fmb_cli_capture(int argc, char **argv);
/* `flexmb run` of a scenario with a mission: section: CSV, OUT.summary.json, summary. */
int fmb_cli_run_mission(fmb_scenario *sc, const fmb_run_options *ro, const char *scen,
                        const char *out, int quiet);
int fmb_cli_compare(int argc, char **argv); /* exit 1 when a tolerance is exceeded */
#ifdef FLEXMB_HAVE_FE
int fmb_cli_modal(int argc, char **argv);
#endif
/* The options of the running commands (run, capture): the scenario, -o, --no-output, -q,
 * --help and the run options (--dt, --t-final, --every, --integrator, --rtol, --atol,
 * --solver, --assembly), as "--opt value" or "--opt=value". */
typedef struct fmb_cli_run_args {
  const char *scenario, *out;
  int no_output, quiet, help;
  fmb_run_options ro;
} fmb_cli_run_args;
/* 0 when parsed (a->help: print the usage), else the exit code (a message was printed). */
int fmb_cli_parse_run_args(const char *cmd, int argc, char **argv, fmb_cli_run_args *a);

/* The shipped models' directory (cli/models_dir.c: $FLEXMB_MODELS, then bin/../share/flexmb/
 * models beside the executable, then the source tree, then ./models), or NULL if none holds
 * them. fmb_cli_models_candidates lists the places in that order, with why each is there. */
const char *fmb_cli_models_dir(void);
int fmb_cli_models_candidates(char dirs[][FMB_PATH_MAX], const char *why[], int max);
/* SIGINT and SIGTERM set ro->stop (the run stops cleanly at its next step); SIGXFSZ is
 * ignored (a file over the size limit is then a write error the run reports); a note on
 * stderr when the run will write a large CSV. */
void fmb_cli_signals_install(fmb_run_options *ro);
void fmb_cli_signals_restore(void);

/* Print "flexmb: <formatted error>" to stderr and return the exit code for err. */
int fmb_cli_report(const fmb_error *err);

#endif
