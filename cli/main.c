/* flexmb: command-line driver. */
#define _POSIX_C_SOURCE 200809L /* open, fstat */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "util/suggest.h"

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
          "  sweep STUDY -o DIR [-j N]   a design study: cases of --set overrides, in parallel\n"
          "  bench [SCENARIO...]       time forward dynamics and Gill steps (--json)\n"
          "  compare A.csv B.csv       max abs/relative errors per column vs reference B\n"
          "                            (eq. 114-117), --tol, --json; exit 1 if exceeded\n"
          "  info MODEL [--json]       bodies, hinges, coordinates, CSV columns; the coupled\n"
          "                            system's highest frequency and largest stable step\n"
          "  export-mjcf MODEL -o X.xml  the rigid part of a model as MuJoCo MJCF (--dt)\n"
          "  vtk MODEL RUN.csv -o DIR  VTK files for ParaView from a run's CSV (--every K,\n"
          "                            --deform-scale S; docs/visualization.md)\n"
#ifdef FLEXMB_HAVE_FE
          "  modal [options] -o FILE   FE modal analysis of a rectangular plate (solar wing)\n"
#endif
          "\n"
          "`flexmb <command> --help` documents each command; `flexmb --version`, `flexmb "
          "--models-dir`.\n"
          "exit codes: 0 success, 2 bad input (a message with file:line), 3 numerical failure,\n"
          "  4 I/O error: a file that cannot be read (missing, a directory, no permission; the\n"
          "  one given or one it names: a model, a modal file, a table) or written, with\n"
          "  errno's text, 5 out of memory; 130/143 a run interrupted by SIGINT/SIGTERM\n"
          "a file's format: decides the command: flexmb-scenario for run (or bench),\n"
          "flexmb-capture for capture (flexmb run runs it as flexmb capture does),\n"
          "flexmb-model for eval (info and export-mjcf take a model or a scenario)\n"
          "file formats: docs/file_formats.md (model, scenario), docs/modal_format.md\n",
          FMB_VERSION_STRING);
  models_help(fp);
}

/* The errno values that say a file cannot be read: absent, a directory, not allowed, ... */
static const int unreadable_errnos[] = {ENOENT, ENOTDIR,      EISDIR, EACCES, EPERM,
                                        ELOOP,  ENAMETOOLONG, EIO,    ENXIO};
#define N_UNREADABLE (int)(sizeof unreadable_errnos / sizeof unreadable_errnos[0])

/* errno's value when path cannot be opened and read as a file (a directory is EISDIR), else
 * 0. A FIFO is opened without waiting for a writer. */
static int cannot_read(const char *path) {
  int fd = open(path, O_RDONLY | O_NONBLOCK);
  if (fd < 0)
    return errno;
  struct stat sb;
  int e = fstat(fd, &sb) != 0 ? errno : S_ISDIR(sb.st_mode) ? EISDIR : 0;
  close(fd);
  return e;
}

/* The rule for a file that cannot be read (README, "Exit codes"; flexmb --help): it is an I/O
 * error, exit 4, with errno's text, whichever file it is (on the command line, or the model,
 * modal or table file another names). An error of bad input is one when the file it names as
 * a whole (no line) cannot be read now, or when its message gives errno's text for an
 * unreadable file after a colon (a loader's "cannot open model file 'X': No such file or
 * directory").
 * Returns that errno, or 0. A generated model names itself in parentheses, no file. */
static int unreadable_cause(const fmb_error *err) {
  if (err->status != FMB_ERR_INPUT)
    return 0;
  if (err->file[0] && err->file[0] != '(' && err->line == 0) {
    int e = cannot_read(err->file);
    for (int k = 0; k < N_UNREADABLE && e; k++)
      if (e == unreadable_errnos[k])
        return e;
  }
  for (int k = 0; k < N_UNREADABLE; k++) {
    char t[128];
    snprintf(t, sizeof t, ": %s", strerror(unreadable_errnos[k]));
    if (strstr(err->msg, t))
      return unreadable_errnos[k];
  }
  return 0;
}

int fmb_cli_report(const fmb_error *err) {
  char buf[2048];
  fmb_error e = *err;
  fmb_overrides_locate(fmb_overrides_active(), &e); /* an overridden field: name the --set */
  int cause = unreadable_cause(err);
  if (cause) {
    e.status = FMB_ERR_IO;
    const char *t = strerror(cause);
    if (!strstr(e.msg, t)) /* the loader's message did not say why: errno's text does */
      snprintf(e.msg, sizeof e.msg, "cannot read it: %s", t);
  }
  fprintf(stderr, "flexmb: %s\n", fmb_error_format(&e, buf, sizeof buf));
  if (e.status == FMB_ERR_INTERRUPTED) /* the shell's convention: 128 + the signal */
    return strstr(e.msg, "(signal 15)") ? 143 : 130;
  return e.status == FMB_OK ? 0 : (int)e.status;
}

/* The command named by argv[1], run; its exit code. */
static int run_command(int argc, char **argv) {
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
  if (!strcmp(cmd, "info"))
    return fmb_cli_info(argc - 1, argv + 1);
  if (!strcmp(cmd, "export-mjcf"))
    return fmb_cli_export_mjcf(argc - 1, argv + 1);
  if (!strcmp(cmd, "sweep"))
    return fmb_cli_sweep(argc - 1, argv + 1);
  if (!strcmp(cmd, "vtk"))
    return fmb_cli_vtk(argc - 1, argv + 1);
#ifdef FLEXMB_HAVE_FE
  if (!strcmp(cmd, "modal"))
    return fmb_cli_modal(argc - 1, argv + 1);
#endif
  static const char *const commands[] = {"run",     "eval",        "capture", "bench",
                                         "compare", "info",        "sweep",   "modal",
                                         "help",    "export-mjcf", "vtk",     NULL};
  const char *near = fmb_suggest_list(cmd, commands);
  fprintf(stderr, "flexmb: unknown command '%s'%s%s%s\n\n", cmd, near ? "; did you mean '" : "",
          near ? near : "", near ? "'?" : "");
  usage(stderr);
  return 2;
}

/* What the command printed on stdout reached it: a full disk (any write error) is an I/O
 * error (exit 4 with errno's text) unless the command failed already. */
static int finish_stdout(int rc) {
  errno = 0;
  int failed = fflush(stdout) != 0, e = errno;
  if (!failed && !ferror(stdout))
    return rc;
  fprintf(stderr, "flexmb: cannot write the output on stdout: %s\n",
          e ? strerror(e) : "a write failed");
  return rc >= 2 ? rc : 4;
}

int main(int argc, char **argv) {
  return finish_stdout(run_command(argc, argv));
}
