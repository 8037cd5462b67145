/* The options every running command shares (flexmb run, flexmb capture): one table, parsed
 * the same way everywhere. "--opt value" and "--opt=value"; numbers must be whole numbers
 * (no trailing text); an unknown option names the closest known one. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "util/suggest.h"

typedef enum {
  OPT_FLAG,
  OPT_PATH,
  OPT_TIME,
  OPT_COUNT,
  OPT_TOL,
  OPT_METHOD,
  OPT_SOLVER,
  OPT_ASM,
  OPT_RESTART,
  OPT_DRIFT
} opt_kind;

typedef struct {
  const char *name, *alias;
  opt_kind kind;
} opt_def;

static const opt_def defs[] = {
    {"--output", "-o", OPT_PATH},
    {"--no-output", NULL, OPT_FLAG},
    {"--quiet", "-q", OPT_FLAG},
    {"--dt", NULL, OPT_TIME},
    {"--t-final", NULL, OPT_TIME},
    {"--every", NULL, OPT_COUNT},
    {"--integrator", NULL, OPT_METHOD},
    {"--rtol", NULL, OPT_TOL},
    {"--atol", NULL, OPT_TOL},
    {"--solver", NULL, OPT_SOLVER},
    {"--assembly", NULL, OPT_ASM},
    {"--restart", NULL, OPT_RESTART},
    {"--max-energy-drift", NULL, OPT_DRIFT},
    {"--max-momentum-drift", NULL, OPT_DRIFT},
    {"--warn-drift", NULL, OPT_DRIFT},
    {"--help", "-h", OPT_FLAG},
};
#define NDEFS (int)(sizeof defs / sizeof defs[0])

static const char *def_name(int i, void *user) {
  (void)user;
  return i < NDEFS ? defs[i].name : NULL;
}

static int bad(const char *cmd, const char *opt, const char *what, const char *val) {
  fprintf(stderr, "flexmb %s: %s needs %s, got '%s'\n", cmd, opt, what, val);
  return 2;
}

/* A finite number > 0 with nothing after it. */
static int parse_positive(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && errno == 0 && isfinite(*v) && *v > 0;
}

/* A whole number from 1 to INT_MAX with nothing after it. */
static int parse_count(const char *s, int *v) {
  char *end;
  errno = 0;
  long k = strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno != 0 || k < 1 || k > INT_MAX)
    return 0;
  *v = (int)k;
  return 1;
}

static int parse_solver(const char *s, fmb_solver_kind *k) {
  static const char *const names[] = {"gauss", "cholesky", "tree"};
  for (int i = 0; i < 3; i++)
    if (!strcmp(s, names[i]))
      return *k = (fmb_solver_kind)i, 1;
  return 0;
}

static int parse_assembly(const char *s, fmb_assembly_kind *k) {
  static const char *const names[] = {"composite", "jourdain", "articulated"};
  for (int i = 0; i < 3; i++)
    if (!strcmp(s, names[i]))
      return *k = (fmb_assembly_kind)i, 1;
  return 0;
}

/* --restart FROM.csv[@T]: the CSV, and the time of its row (default: its last row). */
static int parse_restart(const char *cmd, const char *v, fmb_cli_run_args *a) {
  static char path[FMB_PATH_MAX];
  const char *at = strrchr(v, '@');
  size_t n = at ? (size_t)(at - v) : strlen(v);
  if (n == 0 || n >= sizeof path)
    return bad(cmd, "--restart", "FROM.csv or FROM.csv@T", v);
  memcpy(path, v, n);
  path[n] = '\0';
  a->ro.restart_csv = path;
  if (!at)
    return 0;
  char *end;
  errno = 0;
  a->ro.restart_t = strtod(at + 1, &end);
  if (end == at + 1 || *end != '\0' || errno != 0 || !isfinite(a->ro.restart_t))
    return bad(cmd, "--restart", "FROM.csv@T with T a time of the CSV's t column", v);
  a->ro.restart_t_set = 1;
  return 0;
}

/* --max-energy-drift, --max-momentum-drift, --warn-drift: the health monitor's thresholds. */
static int parse_drift(const char *cmd, const char *name, const char *v, fmb_run_options *ro) {
  double x;
  if (!parse_positive(v, &x))
    return bad(cmd, name, "a positive relative drift", v);
  if (!ro->health_set)
    fmb_health_options_default(&ro->health), ro->health_set = 1;
  if (!strcmp(name, "--max-energy-drift"))
    ro->health.energy_stop = x;
  else if (!strcmp(name, "--max-momentum-drift"))
    ro->health.momentum_stop = x;
  else
    ro->health.energy_warn = ro->health.momentum_warn = x;
  return 0;
}

/* The value of option d into a. 0 on success, else the exit code. */
static int take_value(const char *cmd, const opt_def *d, const char *v, fmb_cli_run_args *a) {
  fmb_run_options *ro = &a->ro;
  switch (d->kind) {
  case OPT_PATH:
    a->out = v;
    return 0;
  case OPT_TIME:
    if (!strcmp(d->name, "--dt"))
      return parse_positive(v, &ro->dt) ? (ro->dt_set = 1, 0)
                                        : bad(cmd, d->name, "a positive number of seconds", v);
    return parse_positive(v, &ro->t_final) ? (ro->t_final_set = 1, 0)
                                           : bad(cmd, d->name, "a positive number of seconds", v);
  case OPT_COUNT:
    return parse_count(v, &ro->output_every) ? (ro->output_every_set = 1, 0)
                                             : bad(cmd, d->name, "a whole number >= 1", v);
  case OPT_TOL: {
    double x;
    if (!parse_positive(v, &x) || !(x < 1))
      return bad(cmd, d->name, "a number in (0, 1)", v);
    if (!strcmp(d->name, "--rtol"))
      ro->rtol = x, ro->rtol_set = 1;
    else
      ro->atol = x, ro->atol_set = 1;
    return 0;
  }
  case OPT_METHOD:
    return fmb_method_from_name(v, &ro->method) ? (ro->method_set = 1, 0)
                                                : bad(cmd, d->name, FMB_METHOD_NAMES, v);
  case OPT_SOLVER:
    return parse_solver(v, &ro->solver) ? (ro->solver_set = 1, 0)
                                        : bad(cmd, d->name, "gauss | cholesky | tree", v);
  case OPT_ASM:
    return parse_assembly(v, &ro->assembly)
               ? (ro->assembly_set = 1, 0)
               : bad(cmd, d->name, "composite | jourdain | articulated", v);
  case OPT_RESTART:
    return parse_restart(cmd, v, a);
  case OPT_DRIFT:
    return parse_drift(cmd, d->name, v, ro);
  case OPT_FLAG:
    break;
  }
  return 0;
}

static const opt_def *find_def(const char *arg, size_t len) {
  for (int k = 0; k < NDEFS; k++)
    if ((strlen(defs[k].name) == len && !strncmp(arg, defs[k].name, len)) ||
        (defs[k].alias && strlen(defs[k].alias) == len && !strncmp(arg, defs[k].alias, len)))
      return &defs[k];
  return NULL;
}

static int unknown_option(const char *cmd, const char *arg, size_t len) {
  char name[64];
  snprintf(name, sizeof name, "%.*s", (int)(len < 63 ? len : 63), arg);
  const char *near = fmb_suggest(name, def_name, NULL);
  fprintf(stderr, "flexmb %s: unknown option '%s'%s%s%s (see flexmb %s --help)\n", cmd, name,
          near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "", cmd);
  return 2;
}

/* One option at argv[*i] (its value may be the next argument). */
static int take_option(const char *cmd, int argc, char **argv, int *i, fmb_cli_run_args *a) {
  const char *arg = argv[*i], *eq = strchr(arg, '=');
  size_t len = eq && arg[1] == '-' ? (size_t)(eq - arg) : strlen(arg);
  const opt_def *d = find_def(arg, len);
  if (!d)
    return unknown_option(cmd, arg, len);
  if (d->kind == OPT_FLAG) {
    if (eq && arg[1] == '-')
      return bad(cmd, d->name, "no value", eq + 1);
    if (!strcmp(d->name, "--help"))
      a->help = 1;
    else if (!strcmp(d->name, "--no-output"))
      a->no_output = 1;
    else
      a->quiet = 1;
    return 0;
  }
  const char *v = eq && arg[1] == '-' ? eq + 1 : (*i + 1 < argc ? argv[++*i] : NULL);
  if (!v) {
    fprintf(stderr, "flexmb %s: option '%s' needs a value\n", cmd, d->name);
    return 2;
  }
  return take_value(cmd, d, v, a);
}

int fmb_cli_parse_run_args(const char *cmd, int argc, char **argv, fmb_cli_run_args *a) {
  memset(a, 0, sizeof *a);
  fmb_run_options_default(&a->ro);
  for (int i = 1; i < argc; i++) {
    int code = 0;
    if (argv[i][0] == '-' && argv[i][1] != '\0')
      code = take_option(cmd, argc, argv, &i, a);
    else if (!a->scenario)
      a->scenario = argv[i];
    else {
      fprintf(stderr, "flexmb %s: unexpected argument '%s' (one scenario per run)\n", cmd, argv[i]);
      code = 2;
    }
    if (code)
      return code;
  }
  if (a->help)
    return 0;
  if (!a->scenario) {
    fprintf(stderr, "flexmb %s: no scenario given (flexmb %s SCENARIO.yaml -o OUT.csv)\n", cmd,
            cmd);
    return 2;
  }
  if (!a->out && !a->no_output) {
    fprintf(stderr, "flexmb %s: no output given: add -o OUT.csv (or --no-output)\n", cmd);
    return 2;
  }
  if (a->out && a->no_output) {
    fprintf(stderr, "flexmb %s: -o and --no-output exclude each other\n", cmd);
    return 2;
  }
  return 0;
}
