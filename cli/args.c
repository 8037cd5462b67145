/* The command line of every command, read the same strict way (cli.h, "Options"): options from
 * a table, "--opt value" or "--opt=value", an unknown option named with the closest known one,
 * a flag given a value or an option without one refused; numbers read whole. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int fmb_cli_bad_value(const char *cmd, const char *opt, const char *what, const char *val) {
  fprintf(stderr, "flexmb %s: %s needs %s, got '%s'\n", cmd, opt, what, val ? val : "");
  return 2;
}

int fmb_cli_parse_long(const char *s, long lo, long hi, long *v) {
  if (!s)
    return 0;
  char *end;
  errno = 0;
  long k = strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno != 0 || k < lo || k > hi)
    return 0;
  *v = k;
  return 1;
}

int fmb_cli_parse_int(const char *s, int lo, int hi, int *v) {
  long k;
  if (!fmb_cli_parse_long(s, lo, hi, &k))
    return 0;
  *v = (int)k;
  return 1;
}

int fmb_cli_parse_double(const char *s, double *v) {
  if (!s)
    return 0;
  char *end;
  errno = 0;
  double x = strtod(s, &end);
  /* ERANGE with a finite result is an underflow to a subnormal or 0: the number as near as
   * a double holds it; an overflow is ±HUGE_VAL, refused as not finite */
  if (end == s || *end != '\0' || !isfinite(x))
    return 0;
  *v = x;
  return 1;
}

typedef struct {
  const fmb_cli_opt *defs;
  int n;
} opt_table;

static const char *opt_name(int i, void *user) {
  const opt_table *t = user;
  return i < t->n ? t->defs[i].name : NULL;
}

/* The option of the table named by the first len characters of arg (name or alias), or -1 */
static int find_opt(const fmb_cli_opt *defs, int n, const char *arg, size_t len) {
  for (int k = 0; k < n; k++)
    if ((strlen(defs[k].name) == len && !strncmp(arg, defs[k].name, len)) ||
        (defs[k].alias && strlen(defs[k].alias) == len && !strncmp(arg, defs[k].alias, len)))
      return k;
  return -1;
}

static int unknown_option(const char *cmd, const fmb_cli_opt *defs, int n, const char *arg,
                          size_t len) {
  char name[64];
  snprintf(name, sizeof name, "%.*s", (int)(len < 63 ? len : 63), arg);
  opt_table t = {defs, n};
  const char *near = fmb_suggest(name, opt_name, &t);
  fprintf(stderr, "flexmb %s: unknown option '%s'%s%s%s (see flexmb %s --help)\n", cmd, name,
          near ? "; did you mean '" : "", near ? near : "", near ? "'?" : "", cmd);
  return 2;
}

int fmb_cli_next_arg(const char *cmd, const fmb_cli_opt *defs, int n, int argc, char **argv, int *i,
                     int *opt, const char **val) {
  const char *arg = argv[*i];
  *opt = -1, *val = arg;
  if (arg[0] != '-' || arg[1] == '\0') /* an operand ("-" alone too) */
    return 0;
  const char *eq = arg[1] == '-' ? strchr(arg, '=') : NULL; /* "--opt=value" */
  size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
  int k = find_opt(defs, n, arg, len);
  if (k < 0)
    return unknown_option(cmd, defs, n, arg, len);
  *opt = k, *val = NULL;
  if (defs[k].kind == FMB_CLI_FLAG)
    return eq ? fmb_cli_bad_value(cmd, defs[k].name, "no value", eq + 1) : 0;
  *val = eq ? eq + 1 : (*i + 1 < argc ? argv[++*i] : NULL);
  if (!*val) { /* named as given: "-o" or "--output" */
    fprintf(stderr, "flexmb %s: option '%.*s' needs a value\n", cmd, (int)len, arg);
    return 2;
  }
  return 0;
}

int fmb_cli_nomem(const char *cmd, const char *what) {
  fprintf(stderr, "flexmb %s: out of memory (%s)\n", cmd, what);
  return 5;
}
