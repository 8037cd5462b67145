/* flexmb compare A.csv B.csv: maximum absolute and relative errors per column (eq. 114-117),
 * B being the reference; exit 1 when a tolerance is exceeded. */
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

/* Parse "X" or "col=X,col2=Y,Z" into tols (percent selects which bound is set). */
static int parse_tols(const char *arg, int percent, fmb_compare_tol *tols, int *n, int max) {
  char buf[4096];
  if (strlen(arg) >= sizeof buf)
    return 0;
  strcpy(buf, arg);
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    char *eq = strchr(tok, '=');
    const char *name = "";
    char *num = tok;
    if (eq) {
      *eq = '\0';
      name = tok;
      num = eq + 1;
      if (!*name || strlen(name) >= FMB_NAME_MAX)
        return 0;
    }
    char *end;
    double v = strtod(num, &end);
    if (end == num || *end || !(v >= 0) || !isfinite(v))
      return 0;
    int k = 0;
    while (k < *n && strcmp(tols[k].column, name))
      k++;
    if (k == *n) {
      if (*n == max)
        return 0;
      memset(&tols[k], 0, sizeof tols[k]);
      snprintf(tols[k].column, FMB_NAME_MAX, "%s", name);
      tols[k].abs = tols[k].percent = -1;
      (*n)++;
    }
    *(percent ? &tols[k].percent : &tols[k].abs) = v;
  }
  return 1;
}

static void json_num(double v) {
  if (isfinite(v))
    printf("%.17g", v);
  else
    printf("null");
}

static void json_str(const char *s) {
  putchar('"');
  for (; *s; s++) {
    if (*s == '"' || *s == '\\')
      printf("\\%c", *s);
    else if ((unsigned char)*s < 0x20)
      printf("\\u%04x", (unsigned char)*s);
    else
      putchar(*s);
  }
  putchar('"');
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

enum { MAXT = 512, MAXC = 1024 };

/* What the command line asks for */
typedef struct {
  const char *pa, *pb;
  int json, quiet;
  fmb_compare_options opt;
  fmb_compare_tol tols[MAXT];
  int ntols;
  char colbuf[16384];
  const char *cols[MAXC];
  int ncols; /* -1: every common column */
} compare_args;

/* --columns LIST: the names, split in place in colbuf; returns 0 or the exit code */
static int parse_columns(compare_args *ca, const char *val) {
  if (strlen(val) >= sizeof ca->colbuf) {
    fprintf(stderr, "flexmb compare: --columns list too long\n");
    return 2;
  }
  strcpy(ca->colbuf, val);
  ca->ncols = 0;
  for (char *tok = strtok(ca->colbuf, ","); tok; tok = strtok(NULL, ","))
    if (ca->ncols < MAXC)
      ca->cols[ca->ncols++] = tok;
  if (ca->ncols == 0) {
    fprintf(stderr, "flexmb compare: --columns needs at least one column name\n");
    return 2;
  }
  return 0;
}

/* Option a with its value val (NULL if none); *used = 1 if val was taken. Returns -1 to go on,
 * else the exit code. */
static int parse_option(compare_args *ca, const char *a, const char *val, int *used) {
  *used = 0;
  if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
    compare_usage(stdout);
    return 0;
  }
  if (!strcmp(a, "--json")) {
    ca->json = 1;
    return -1;
  }
  if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
    ca->quiet = 1;
    return -1;
  }
  int tol = !strcmp(a, "--tol") || !strcmp(a, "--tol-percent");
  if (!tol && strcmp(a, "--columns") && strcmp(a, "--interp")) {
    fprintf(stderr, "flexmb compare: unknown option '%s' (see flexmb compare --help)\n", a);
    return 2;
  }
  if (!val) {
    fprintf(stderr, "flexmb compare: option '%s' needs a value\n", a);
    return 2;
  }
  *used = 1;
  if (tol) {
    if (!parse_tols(val, a[5] == '-', ca->tols, &ca->ntols, MAXT)) {
      fprintf(stderr, "flexmb compare: %s needs a number >= 0 or a list col=X,... (got '%s')\n", a,
              val);
      return 2;
    }
  } else if (!strcmp(a, "--columns")) {
    int rc = parse_columns(ca, val);
    if (rc)
      return rc;
  } else if (!strcmp(val, "cubic")) {
    ca->opt.interp = FMB_INTERP_CUBIC;
  } else if (!strcmp(val, "linear")) {
    ca->opt.interp = FMB_INTERP_LINEAR;
  } else {
    fprintf(stderr, "flexmb compare: --interp must be cubic or linear\n");
    return 2;
  }
  return -1;
}

/* The command line into ca: options and the two files. Returns -1 to go on, else the exit
 * code. */
static int parse_compare_args(int argc, char **argv, compare_args *ca) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (a[0] == '-' && a[1]) {
      int used, rc = parse_option(ca, a, i + 1 < argc ? argv[i + 1] : NULL, &used);
      if (rc >= 0)
        return rc;
      i += used;
    } else if (!ca->pa) {
      ca->pa = a;
    } else if (!ca->pb) {
      ca->pb = a;
    } else {
      fprintf(stderr, "flexmb compare: unexpected argument '%s'\n", a);
      return 2;
    }
  }
  if (!ca->pa || !ca->pb) {
    compare_usage(stderr);
    return 2;
  }
  return -1;
}

/* flexmb compare A B: parse, compare the files, print; exit 1 when a tolerance is exceeded */
int fmb_cli_compare(int argc, char **argv) {
  static compare_args ca; /* large: kept off the stack */
  memset(&ca, 0, sizeof ca);
  fmb_compare_options_default(&ca.opt);
  ca.ncols = -1;
  int rc = parse_compare_args(argc, argv, &ca);
  if (rc >= 0)
    return rc;
  if (ca.ncols > 0) {
    ca.opt.columns = ca.cols;
    ca.opt.n_columns = ca.ncols;
  }
  ca.opt.tols = ca.tols;
  ca.opt.n_tols = ca.ntols;
  fmb_error err;
  fmb_compare_result res;
  if (fmb_compare_files(ca.pa, ca.pb, &ca.opt, &res, &err) != FMB_OK)
    return fmb_cli_report(&err);
  if (ca.json)
    print_json(ca.pa, ca.pb, &res);
  else
    print_table(ca.pa, ca.pb, &res, ca.quiet);
  int code = res.n_exceeded ? 1 : 0;
  fmb_compare_result_free(&res);
  return code;
}
