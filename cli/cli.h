/* flexmb command-line driver: subcommands. Each returns the process exit code:
 * 0 success, 2 bad input, 3 numerical failure (4 I/O, 5 out of memory). */
#ifndef FLEXMB_CLI_H
#define FLEXMB_CLI_H

#include "flexmb/flexmb.h"

int fmb_cli_run(int argc, char **argv);
int fmb_cli_bench(int argc, char **argv);
int fmb_cli_eval(int argc, char **argv);
#ifdef FLEXMB_HAVE_FE
int fmb_cli_modal(int argc, char **argv);
#endif
/* Print "flexmb: <formatted error>" to stderr and return the exit code for err. */
int fmb_cli_report(const fmb_error *err);

#endif
