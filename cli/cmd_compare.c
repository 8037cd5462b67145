/* flexmb compare A.csv B.csv: maximum absolute and relative errors per column (eq. 114-117),
 * B being the reference; exit 1 when a tolerance is exceeded. */
#define _POSIX_C_SOURCE 200809L /* strdup */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "flexmb/compare.h"

static void compare_usage(FILE *fp) {
  fprintf(
      fp,
      "usage: flexmb compare A.csv B.csv [--columns c1,c2,...] [--tol X | --tol col=X,...]\n"
      "                      [--tol-percent P | --tol-percent col=P,...] [--json]\n"
      "\n"
      "Compares trace A against the reference trace B, column by column, with the error\n"
      "measures of the paper's verification (eq. 114-117):\n"
      "  abs_max          = max_t |a(t) - b(t)|                      (eq. 114)\n"
      "  rel_max_percent  = abs_max / max_t |b(t)| x 100             (eq. 115)\n"
      "Both files are CSV with a header row and a time column 't' (or 'time'), strictly\n"
      "increasing; lines starting with '#' are skipped. When every time of B in the common\n"
      "interval is a time of A (same grid, or B subsampled from it) the traces are compared\n"
      "at those times; otherwise B is interpolated (cubic, see --interp) onto A's times\n"
      "inside B's time range, and A's rows outside it are left out (the summary says how\n"
      "many). Traces whose time ranges do not overlap are bad input.\n"
      "\n"
      "options:\n"
      "  --columns LIST        compare these columns (comma-separated; default: every\n"
      "                        column present in both files, time excluded)\n"
      "  --tol X               bound on abs_max for every column\n"
      "  --tol col=X,...       per-column bounds on abs_max; a bare X in the list is the\n"
      "                        default for the other columns (e.g. --tol 1e-6,x1=1e-9)\n"
      "  --tol-percent P[,col=P...]  the same for rel_max_percent (in %%)\n"
      "  --interp cubic|linear interpolation of B onto A's times (default cubic: local\n"
      "                        4-point Lagrange)\n"
      "  --json                machine-readable output on stdout instead of the table:\n"
      "                        {\"columns\": {\"theta1\": {\"abs_max\": ..., \"rel_max_percent\":\n"
      "                        ..., \"ref_max_abs\": ..., \"t_at_max\": ..., \"tol\": ...,\n"
      "                        \"tol_percent\": ..., \"pass\": true}, ...}, \"pass\": ..., ...}\n"
      "                        (null for a bound not given or a value that is not finite)\n"
      "  -q, --quiet           print only the columns that exceed their tolerance\n"
      "\n"
      "exit codes: 0 every column within its tolerance (or no tolerance given),\n"
      "            1 a tolerance exceeded or a difference not finite (NaN/inf),\n"
      "            2 bad input (missing file, malformed CSV with file:line, no common\n"
      "              column, unknown column, time ranges that do not overlap)\n");
}

static void json_num(double v) {
  if (isfinite(v))
    printf("%.17g", v);
  else
    printf("null");
}

static void json_str(const char *s) {
  fmb_json_write_string(stdout, s);
}

static void print_json(const char *pa, const char *pb, const fmb_compare_result *r) {
  printf("{\n  \"a\": ");
  json_str(pa);
  printf(",\n  \"reference\": ");
  json_str(pb);
  printf(",\n  \"points\": %ld,\n  \"t_first\": ", r->n_points);
  json_num(r->t_first);
  printf(",\n  \"t_last\": ");
  json_num(r->t_last);
  printf(",\n  \"interpolated\": %s,\n  \"a_rows_outside\": %ld,\n",
         r->interpolated ? "true" : "false", r->a_rows_outside);
  printf("  \"columns_only_in_a\": %d,\n  \"columns_only_in_reference\": %d,\n", r->n_only_a,
         r->n_only_b);
  printf("  \"columns\": {");
  for (int c = 0; c < r->n_columns; c++) {
    const fmb_compare_column *col = &r->columns[c];
    printf(c ? ",\n    " : "\n    ");
    json_str(col->name);
    printf(": {\"abs_max\": ");
    json_num(col->abs_max);
    printf(", \"rel_max_percent\": ");
    json_num(col->rel_max_percent);
    printf(", \"ref_max_abs\": ");
    json_num(col->ref_max_abs);
    printf(", \"t_at_max\": ");
    json_num(col->t_at_max);
    printf(", \"tol\": ");
    json_num(col->tol_abs);
    printf(", \"tol_percent\": ");
    json_num(col->tol_percent);
    printf(", \"pass\": %s}", col->exceeded ? "false" : "true");
  }
  printf("\n  },\n  \"exceeded\": %d,\n  \"pass\": %s\n}\n", r->n_exceeded,
         r->n_exceeded ? "false" : "true");
}

static void fmt_tol(char *buf, size_t n, const fmb_compare_column *col) {
  if (col->tol_abs >= 0 && col->tol_percent >= 0)
    snprintf(buf, n, "%.3g, %.3g%%", col->tol_abs, col->tol_percent);
  else if (col->tol_abs >= 0)
    snprintf(buf, n, "%.3g", col->tol_abs);
  else if (col->tol_percent >= 0)
    snprintf(buf, n, "%.3g%%", col->tol_percent);
  else
    snprintf(buf, n, "-");
}

static void print_table(const char *pa, const char *pb, const fmb_compare_result *r, int quiet) {
  if (!quiet) {
    printf("flexmb compare: %s against the reference %s\n", pa, pb);
    if (r->interpolated)
      printf("  reference interpolated onto %ld times of A in [%g, %g] s", r->n_points, r->t_first,
             r->t_last);
    else
      printf("  %ld common times in [%g, %g] s, no interpolation", r->n_points, r->t_first,
             r->t_last);
    if (r->a_rows_outside)
      printf("; %ld rows of A outside the reference's time range left out", r->a_rows_outside);
    printf("\n");
    if (r->n_only_a || r->n_only_b)
      printf("  not compared: %d columns only in A, %d only in the reference\n", r->n_only_a,
             r->n_only_b);
    printf("\n%-20s %14s %14s %14s %10s %16s  %s\n", "column", "abs_max", "max|ref|", "rel_max_%",
           "t_at_max", "tolerance", "status");
    printf("%-20s %14s %14s %14s %10s %16s\n", "", "(eq. 114)", "", "(eq. 115)", "(s)", "");
  }
  for (int c = 0; c < r->n_columns; c++) {
    const fmb_compare_column *col = &r->columns[c];
    if (quiet && !col->exceeded)
      continue;
    char tol[64];
    fmt_tol(tol, sizeof tol, col);
    printf("%-20s %14.6e %14.6e %14.6e %10.4g %16s  %s\n", col->name, col->abs_max,
           col->ref_max_abs, col->rel_max_percent, col->t_at_max, tol,
           col->exceeded ? "EXCEEDED" : "ok");
  }
  if (!quiet || r->n_exceeded)
    printf("%s%d of %d columns exceed their tolerance\n", quiet ? "" : "\n", r->n_exceeded,
           r->n_columns);
}

/* What the command line asks for (its lists as long as given) */
typedef struct {
  const char *pa, *pb;
  int json, quiet;
  fmb_compare_options opt;
  fmb_compare_tol *tols; /* [ntols] */
  int ntols;
  char *colbuf;      /* --columns, split in place */
  const char **cols; /* [ncols] into colbuf */
  int ncols;         /* -1: every common column */
} compare_args;

static void compare_args_free(compare_args *ca) {
  free(ca->tols);
  free(ca->colbuf);
  free((void *)ca->cols);
}

/* The tolerance of column name ("" for the default), added if new (abs and percent unset) */
static fmb_compare_tol *tol_of(compare_args *ca, const char *name) {
  for (int k = 0; k < ca->ntols; k++)
    if (!strcmp(ca->tols[k].column, name))
      return &ca->tols[k];
  fmb_compare_tol *nt = realloc(ca->tols, sizeof *nt * (size_t)(ca->ntols + 1));
  if (!nt)
    return NULL;
  ca->tols = nt;
  fmb_compare_tol *t = &ca->tols[ca->ntols++];
  memset(t, 0, sizeof *t);
  snprintf(t->column, FMB_NAME_MAX, "%s", name);
  t->abs = t->percent = -1;
  return t;
}

/* --tol or --tol-percent (opt) with "X" or "col=X,col2=Y,Z" into ca's tolerances. Returns 0 or
 * the exit code. */
static int parse_tols(compare_args *ca, const char *opt, const char *arg) {
  static const char what[] = "a number >= 0 or a list col=X,... of them";
  int percent = !strcmp(opt, "--tol-percent"), rc = 0;
  char *buf = strdup(arg);
  if (!buf)
    return fmb_cli_nomem("compare", opt);
  for (char *tok = strtok(buf, ","); tok && !rc; tok = strtok(NULL, ",")) {
    char *eq = strchr(tok, '='), *num = eq ? eq + 1 : tok;
    const char *name = "";
    if (eq) {
      *eq = '\0', name = tok;
      if (!*name || strlen(name) >= FMB_NAME_MAX) {
        rc = fmb_cli_bad_value("compare", opt, what, arg);
        break;
      }
    }
    double v;
    fmb_compare_tol *t;
    if (!fmb_cli_parse_double(num, &v) || !(v >= 0))
      rc = fmb_cli_bad_value("compare", opt, what, arg);
    else if (!(t = tol_of(ca, name)))
      rc = fmb_cli_nomem("compare", opt);
    else
      *(percent ? &t->percent : &t->abs) = v;
  }
  free(buf);
  return rc;
}

/* --columns LIST: the names, split in place in a copy; returns 0 or the exit code */
static int parse_columns(compare_args *ca, const char *val) {
  free(ca->colbuf);
  free((void *)ca->cols);
  size_t n = 1;
  for (const char *c = val; *c; c++)
    n += *c == ',';
  ca->colbuf = strdup(val);
  ca->cols = malloc(sizeof *ca->cols * n);
  if (!ca->colbuf || !ca->cols)
    return fmb_cli_nomem("compare", "--columns");
  ca->ncols = 0;
  for (char *tok = strtok(ca->colbuf, ","); tok; tok = strtok(NULL, ","))
    ca->cols[ca->ncols++] = tok;
  if (ca->ncols == 0)
    return fmb_cli_bad_value("compare", "--columns", "at least one column name", val);
  return 0;
}

enum { O_HELP = FMB_CLI_FLAG, O_JSON = 100, O_QUIET, O_TOL, O_COLUMNS, O_INTERP };
static const fmb_cli_opt compare_opts[] = {
    {"--help", "-h", FMB_CLI_FLAG}, {"--json", NULL, FMB_CLI_FLAG}, {"--quiet", "-q", FMB_CLI_FLAG},
    {"--tol", NULL, O_TOL},         {"--tol-percent", NULL, O_TOL}, {"--columns", NULL, O_COLUMNS},
    {"--interp", NULL, O_INTERP},
};
#define N_COMPARE_OPTS (int)(sizeof compare_opts / sizeof compare_opts[0])

/* Option k with its value val (NULL for a flag). Returns -1 to go on, else the exit code. */
static int take_option(compare_args *ca, int k, const char *val) {
  const fmb_cli_opt *o = &compare_opts[k];
  int rc = 0;
  if (!strcmp(o->name, "--help")) {
    compare_usage(stdout);
    return 0;
  }
  if (!strcmp(o->name, "--json"))
    ca->json = 1;
  else if (!strcmp(o->name, "--quiet"))
    ca->quiet = 1;
  else if (o->kind == O_TOL)
    rc = parse_tols(ca, o->name, val);
  else if (o->kind == O_COLUMNS)
    rc = parse_columns(ca, val);
  else if (!strcmp(val, "cubic"))
    ca->opt.interp = FMB_INTERP_CUBIC;
  else if (!strcmp(val, "linear"))
    ca->opt.interp = FMB_INTERP_LINEAR;
  else
    rc = fmb_cli_bad_value("compare", o->name, "cubic or linear", val);
  return rc ? rc : -1;
}

/* The command line into ca: options and the two files. Returns -1 to go on, else the exit
 * code. */
static int parse_compare_args(int argc, char **argv, compare_args *ca) {
  for (int i = 1; i < argc; i++) {
    int k;
    const char *v;
    int rc = fmb_cli_next_arg("compare", compare_opts, N_COMPARE_OPTS, argc, argv, &i, &k, &v);
    if (rc)
      return rc;
    if (k >= 0) {
      if ((rc = take_option(ca, k, v)) >= 0)
        return rc;
    } else if (!ca->pa) {
      ca->pa = v;
    } else if (!ca->pb) {
      ca->pb = v;
    } else {
      fprintf(stderr, "flexmb compare: unexpected argument '%s' (two files: A.csv B.csv)\n", v);
      return 2;
    }
  }
  if (!ca->pa || !ca->pb) {
    fprintf(stderr, "flexmb compare: %s (flexmb compare A.csv B.csv [options]; see --help)\n",
            ca->pa ? "no reference file B.csv given" : "no files given");
    return 2;
  }
  return -1;
}

/* The files compared as ca asks, the result printed; exit 1 when a tolerance is exceeded */
static int compare_files(compare_args *ca) {
  if (ca->ncols > 0) {
    ca->opt.columns = ca->cols;
    ca->opt.n_columns = ca->ncols;
  }
  ca->opt.tols = ca->tols;
  ca->opt.n_tols = ca->ntols;
  fmb_error err;
  fmb_compare_result res;
  if (fmb_compare_files(ca->pa, ca->pb, &ca->opt, &res, &err) != FMB_OK)
    return fmb_cli_report(&err);
  if (ca->json)
    print_json(ca->pa, ca->pb, &res);
  else
    print_table(ca->pa, ca->pb, &res, ca->quiet);
  int code = res.n_exceeded ? 1 : 0;
  fmb_compare_result_free(&res);
  return code;
}

/* flexmb compare A B: parse, then compare_files */
int fmb_cli_compare(int argc, char **argv) {
  compare_args ca;
  memset(&ca, 0, sizeof ca);
  fmb_compare_options_default(&ca.opt);
  ca.ncols = -1;
  int rc = parse_compare_args(argc, argv, &ca);
  if (rc < 0)
    rc = compare_files(&ca);
  compare_args_free(&ca);
  return rc;
}
