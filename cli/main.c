/* flexmb: command-line driver. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* the models' search order (cli/models_dir.c), each place with its path, and the one found */
static void models_help(FILE *fp) {
  char dirs[4][FMB_PATH_MAX];
  const char *why[4];
  int n = fmb_cli_models_candidates(dirs, why, 4);
  const char *found = fmb_cli_models_dir();
  fprintf(fp, "\nshipped models (`flexmb bench` without scenarios; `flexmb --models-dir` prints "
              "the directory):\nthe first of these that holds them, in order: $FLEXMB_MODELS, "
              "bin/../share/flexmb/models\nbeside the executable (an installed flexmb), the "
              "source tree, ./models\n");
  for (int k = 0; k < n; k++)
    fprintf(fp, "  %d. %-22s %s\n", k + 1, why[k], dirs[k]);
  fprintf(fp, "found: %s\n", found ? found : "none");
}

static void usage(FILE *fp) {
  fprintf(fp,
          "flexmb %s - rigid-flexible multibody dynamics of a flexible-base space robot\n"
          "\n"
          "usage: flexmb <command> [options]\n"
          "\n"
          "commands:\n"
          "  run SCENARIO -o OUT.csv   integrate a scenario, write a CSV trajectory\n"
          "  eval MODEL STATES.csv     print generalized accelerations for given states\n"
          "  capture SCENARIO -o OUT.csv  a whole capture: approach, contact, capture, after\n"
          "  bench [SCENARIO...]       time forward dynamics and Gill steps (--json)\n"
          "  compare A.csv B.csv       max abs/relative errors per column vs reference B\n"
          "                            (eq. 114-117), --tol, --json; exit 1 if exceeded\n"
#ifdef FLEXMB_HAVE_FE
          "  modal [options] -o FILE   FE modal analysis of a rectangular plate (solar wing)\n"
#endif
          "\n"
          "`flexmb <command> --help` documents each command; `flexmb --version`, `flexmb "
          "--models-dir`.\n"
          "exit codes: 0 success, 2 bad input, 3 numerical failure, 4 I/O error, 5 out of "
          "memory\n"
          "file formats: docs/file_formats.md (model, scenario), docs/modal_format.md\n",
          FMB_VERSION_STRING);
  models_help(fp);
}

int fmb_cli_report(const fmb_error *err) {
  char buf[2048];
  fprintf(stderr, "flexmb: %s\n", fmb_error_format(err, buf, sizeof buf));
  if (err->status == FMB_ERR_INTERRUPTED) /* the shell's convention: 128 + the signal */
    return strstr(err->msg, "(signal 15)") ? 143 : 130;
  return err->status == FMB_OK ? 0 : (int)err->status;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const char *cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    usage(stdout);
    return 0;
  }
  if (!strcmp(cmd, "--models-dir")) {
    const char *dir = fmb_cli_models_dir();
    if (!dir) {
      fprintf(stderr, "flexmb: the shipped models are not found\n");
      models_help(stderr);
      return 2;
    }
    printf("%s\n", dir);
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    printf("flexmb %s\n", FMB_VERSION_STRING);
    return 0;
  }
  if (!strcmp(cmd, "run"))
    return fmb_cli_run(argc - 1, argv + 1);
  if (!strcmp(cmd, "bench"))
    return fmb_cli_bench(argc - 1, argv + 1);
  if (!strcmp(cmd, "eval"))
    return fmb_cli_eval(argc - 1, argv + 1);
  if (!strcmp(cmd, "capture"))
    return fmb_cli_capture(argc - 1, argv + 1);
  if (!strcmp(cmd, "compare"))
    return fmb_cli_compare(argc - 1, argv + 1);
#ifdef FLEXMB_HAVE_FE
  if (!strcmp(cmd, "modal"))
    return fmb_cli_modal(argc - 1, argv + 1);
#endif
  fprintf(stderr, "flexmb: unknown command '%s'\n\n", cmd);
  usage(stderr);
  return 2;
}
