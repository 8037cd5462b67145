/* Trace comparison (src/run/compare.c, cli/cmd_compare.c) on traces whose errors are known:
 * eq. 114-115 values, time of the maximum, alignment of different grids by interpolation,
 * tolerances and exit codes, bad input named with file:line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/compare.h"
#include "testshell.h"
#include "testutil.h"

static char out[16384];

static int sh(const char *cmd) {
  return tu_sh(cmd, "compare_out.txt", out, sizeof out);
}

/* A: x = sin t with +1e-4 at t = 0.5, y = cos t with +2e-3 at t = 1, z only in A;
 * B (reference): x = sin t, y = cos t, same grid 0, 0.01, ..., 2 */
static void write_pair(void) {
  FILE *a = fopen("cmp_a.csv", "w"), *b = fopen("cmp_b.csv", "w");
  fprintf(a, "t,x,y,z\n");
  fprintf(b, "# a reference with a comment line\nt,y,x\n");
  for (int k = 0; k <= 200; k++) {
    double t = 0.01 * k;
    fprintf(a, "%.17g,%.17g,%.17g,%d\n", t, sin(t) + (k == 50 ? 1e-4 : 0),
            cos(t) + (k == 100 ? 2e-3 : 0), k);
    fprintf(b, "%.17g,%.17g,%.17g\n", t, cos(t), sin(t));
  }
  fclose(a);
  fclose(b);
}

static void test_known_errors(void) {
  write_pair();
  fmb_compare_result r;
  fmb_error err;
  CHECK(fmb_compare_files("cmp_a.csv", "cmp_b.csv", NULL, &r, &err) == FMB_OK);
  CHECK(r.n_columns == 2 && r.n_points == 201 && !r.interpolated && r.n_only_a == 1);
  const fmb_compare_column *x = fmb_compare_find(&r, "x"), *y = fmb_compare_find(&r, "y");
  CHECK(x && y);
  if (x && y) {
    CHECK_NEAR(x->abs_max, 1e-4, 1e-15);
    CHECK_NEAR(x->t_at_max, 0.5, 1e-12);
    CHECK_NEAR(x->ref_max_abs, sin(1.57), 1e-15); /* sin peaks at the sample t = 1.57 */
    CHECK_NEAR(x->rel_max_percent, 1e-4 / sin(1.57) * 100, 1e-12);
    CHECK_NEAR(y->abs_max, 2e-3, 1e-15);
    CHECK_NEAR(y->rel_max_percent, 0.2, 1e-12); /* max |cos| = 1 at t = 0 */
    CHECK(!x->exceeded && !y->exceeded && r.n_exceeded == 0);
  }
  fmb_compare_result_free(&r);

  /* tolerances: a default and a per-column bound, absolute and relative */
  fmb_compare_tol tols[2] = {{"", 1e-3, -1}, {"y", -1, 0.1}};
  fmb_compare_options opt;
  fmb_compare_options_default(&opt);
  opt.tols = tols;
  opt.n_tols = 2;
  CHECK(fmb_compare_files("cmp_a.csv", "cmp_b.csv", &opt, &r, &err) == FMB_OK);
  x = fmb_compare_find(&r, "x"), y = fmb_compare_find(&r, "y");
  CHECK(x && !x->exceeded && y && y->exceeded && r.n_exceeded == 1); /* 0.2 % > 0.1 % */
  fmb_compare_result_free(&r);

  /* an unknown column */
  const char *cols[] = {"x", "nope"};
  fmb_compare_options_default(&opt);
  opt.columns = cols;
  opt.n_columns = 2;
  CHECK(fmb_compare_files("cmp_a.csv", "cmp_b.csv", &opt, &r, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "nope") != NULL);
}

/* B on another grid: cubic interpolation is accurate to O(h^4), linear to O(h^2) */
static void test_interpolation(void) {
  FILE *a = fopen("int_a.csv", "w"), *b = fopen("int_b.csv", "w");
  fprintf(a, "t,x\n");
  fprintf(b, "time,x\n");
  for (int k = 0; k <= 200; k++)
    fprintf(a, "%.17g,%.17g\n", 0.01 * k, sin(0.01 * k));
  for (int k = 0; 0.003 + 0.007 * k <= 1.9; k++)
    fprintf(b, "%.17g,%.17g\n", 0.003 + 0.007 * k, sin(0.003 + 0.007 * k));
  fclose(a);
  fclose(b);
  fmb_compare_result r;
  fmb_error err;
  fmb_compare_options opt;
  fmb_compare_options_default(&opt);
  CHECK(fmb_compare_files("int_a.csv", "int_b.csv", &opt, &r, &err) == FMB_OK);
  const fmb_compare_column *x = fmb_compare_find(&r, "x");
  CHECK(r.interpolated && r.a_rows_outside == 1 + 10); /* t = 0 and t = 1.90 .. 2.00 */
  CHECK(r.n_points == 201 - 11);
  /* 4-point Lagrange: |error| <= max|f''''| (3h/2)(h/2)(h/2)(3h/2) / 24 = 0.0234 h^4 */
  CHECK(x && x->abs_max < 0.0234 * pow(0.007, 4) && x->abs_max > 0);
  fmb_compare_result_free(&r);
  opt.interp = FMB_INTERP_LINEAR;
  CHECK(fmb_compare_files("int_a.csv", "int_b.csv", &opt, &r, &err) == FMB_OK);
  x = fmb_compare_find(&r, "x");
  /* linear: |error| <= h^2/8 max|f''|, reached near the maximum of |sin| */
  CHECK(x && x->abs_max < 0.007 * 0.007 / 8 && x->abs_max > 0.5 * 0.007 * 0.007 / 8);
  fmb_compare_result_free(&r);
}

static void test_bad_input(void) {
  fmb_compare_result r;
  fmb_error err;
  tu_write_file("bad_fields.csv", "t,x\n0,1\n0.1,2,3\n");
  CHECK(fmb_compare_files("bad_fields.csv", "cmp_b.csv", NULL, &r, &err) == FMB_ERR_INPUT);
  CHECK(err.line == 3 && strstr(err.file, "bad_fields.csv") != NULL);
  tu_write_file("bad_num.csv", "t,x\n0,1\n0.1,abc\n");
  CHECK(fmb_compare_files("cmp_a.csv", "bad_num.csv", NULL, &r, &err) == FMB_ERR_INPUT);
  CHECK(err.line == 3 && !strcmp(err.where, "x") && strstr(err.msg, "abc") != NULL);
  tu_write_file("bad_time.csv", "t,x\n0,1\n0,2\n");
  CHECK(fmb_compare_files("bad_time.csv", "cmp_b.csv", NULL, &r, &err) == FMB_ERR_INPUT);
  CHECK(err.line == 3);
  tu_write_file("no_time.csv", "s,x\n0,1\n");
  CHECK(fmb_compare_files("no_time.csv", "cmp_b.csv", NULL, &r, &err) == FMB_ERR_INPUT);
  tu_write_file("other_cols.csv", "t,u,v\n0,1,2\n1,1,2\n");
  CHECK(fmb_compare_files("other_cols.csv", "cmp_b.csv", NULL, &r, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "no column in common") != NULL);
  tu_write_file("late.csv", "t,x\n5,1\n6,1\n");
  CHECK(fmb_compare_files("late.csv", "cmp_b.csv", NULL, &r, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "do not overlap") != NULL);
  /* a file that cannot be read is an I/O error with errno's text: missing, a directory */
  CHECK(fmb_compare_files("missing.csv", "cmp_b.csv", NULL, &r, &err) == FMB_ERR_IO);
  CHECK(strstr(err.file, "missing.csv") != NULL);
  CHECK(strstr(err.msg, "No such file or directory") != NULL);
  CHECK(fmb_compare_files(".", "cmp_b.csv", NULL, &r, &err) == FMB_ERR_IO);
  CHECK(strstr(err.msg, "Is a directory") != NULL);
}

/* A NUL byte ends a C string: the rest of its line (and file) would be lost, and a trace
 * whose differing rows follow one would pass. Refused with its line and character. */
static void test_nul_byte(void) {
  static const char a[] = "t,x\n0,1\n1,2\0,9\n2,100\n";
  FILE *fp = fopen("nul_a.csv", "wb");
  CHECK(fp != NULL);
  if (fp) {
    fwrite(a, 1, sizeof a - 1, fp);
    fclose(fp);
  }
  tu_write_file("nul_b.csv", "t,x\n0,1\n1,2\n2,3\n");
  fmb_compare_result r;
  fmb_error err;
  CHECK(fmb_compare_files("nul_a.csv", "nul_b.csv", NULL, &r, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.file, "nul_a.csv") != NULL);
  CHECK(err.line == 3);
  CHECK(strstr(err.msg, "NUL byte at character 4") != NULL);
  /* a NUL as the file's last byte, after the last row */
  fp = fopen("nul_end.csv", "wb");
  if (fp) {
    fwrite("t,x\n0,1\n1,2\n\0", 1, 13, fp);
    fclose(fp);
  }
  CHECK(fmb_compare_files("nul_b.csv", "nul_end.csv", NULL, &r, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.file, "nul_end.csv") != NULL && err.line == 4);
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "%s compare nul_a.csv nul_b.csv", FLEXMB_CLI);
  CHECK(sh(cmd) == 2);
  CHECK(strstr(out, "nul_a.csv:3: a NUL byte") != NULL);
}

static void test_cli(void) {
  char cmd[2048];
  write_pair();
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv", FLEXMB_CLI);
  CHECK(sh(cmd) == 0);
  CHECK(strstr(out, "eq. 114") != NULL && strstr(out, "1.000000e-04") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --tol 3e-3", FLEXMB_CLI);
  CHECK(sh(cmd) == 0);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --tol 3e-3,y=1e-3", FLEXMB_CLI);
  CHECK(sh(cmd) == 1);
  CHECK(strstr(out, "EXCEEDED") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --columns x --tol 1e-5 --json",
           FLEXMB_CLI);
  CHECK(sh(cmd) == 1);
  CHECK(strstr(out, "\"columns\": {") != NULL);
  const char *ax = strstr(out, "\"x\": {\"abs_max\": ");
  CHECK(ax != NULL);
  if (ax)
    CHECK_NEAR(strtod(ax + strlen("\"x\": {\"abs_max\": "), NULL), 1e-4, 1e-15);
  CHECK(strstr(out, "\"rel_max_percent\": ") != NULL && strstr(out, "\"y\"") == NULL);
  CHECK(strstr(out, "\"pass\": false") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --tol-percent 0.5 --json", FLEXMB_CLI);
  CHECK(sh(cmd) == 0);
  CHECK(strstr(out, "\"pass\": true\n}") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv bad_num.csv", FLEXMB_CLI);
  CHECK(sh(cmd) == 2);
  CHECK(strstr(out, "bad_num.csv:3") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv missing.csv", FLEXMB_CLI);
  CHECK(sh(cmd) == 4);
  CHECK(strstr(out, "missing.csv: cannot open the CSV file: No such file or directory") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv other_cols.csv", FLEXMB_CLI);
  CHECK(sh(cmd) == 2);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --tol x=", FLEXMB_CLI);
  CHECK(sh(cmd) == 2);
  /* a diverged trace: NaN fails even without a tolerance */
  tu_write_file("nan.csv", "t,x\n0,0\n0.01,nan\n");
  snprintf(cmd, sizeof cmd, "%s compare nan.csv cmp_b.csv --json", FLEXMB_CLI);
  CHECK(sh(cmd) == 1);
  CHECK(strstr(out, "\"abs_max\": null") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare --help", FLEXMB_CLI);
  CHECK(sh(cmd) == 0);
  CHECK(strstr(out, "--tol") != NULL && strstr(out, "--json") != NULL);
  /* options read strictly: --opt=value, numbers whole, unknown ones named */
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --tol=3e-3 --columns=y", FLEXMB_CLI);
  CHECK(sh(cmd) == 0);
  CHECK(strstr(out, "\ny ") != NULL && strstr(out, "\nx ") == NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --tol 3e-3x", FLEXMB_CLI);
  CHECK(sh(cmd) == 2);
  CHECK(strstr(out, "got '3e-3x'") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --colums x", FLEXMB_CLI);
  CHECK(sh(cmd) == 2);
  CHECK(strstr(out, "did you mean '--columns'?") != NULL);
  snprintf(cmd, sizeof cmd, "%s compare cmp_a.csv cmp_b.csv --interp", FLEXMB_CLI);
  CHECK(sh(cmd) == 2);
  CHECK(strstr(out, "option '--interp' needs a value") != NULL);
  /* more columns than any fixed table held: 2000 named, the last one differing */
  for (int f = 0; f < 2; f++) {
    FILE *wa = fopen(f ? "wide2.csv" : "wide.csv", "w");
    if (!wa)
      continue;
    fprintf(wa, "t");
    for (int c = 0; c < 2000; c++)
      fprintf(wa, ",c%d", c);
    for (int k = 0; k < 2; k++) {
      fprintf(wa, "\n%d", k);
      for (int c = 0; c < 2000; c++)
        fprintf(wa, ",%d", c == 1999 && f ? k : 0);
    }
    fprintf(wa, "\n");
    fclose(wa);
  }
  char *big = malloc(32000);
  if (big) {
    size_t n = (size_t)snprintf(big, 32000, "%s compare wide.csv wide2.csv -q --tol 0.5 --columns ",
                                FLEXMB_CLI);
    for (int c = 0; c < 2000; c++)
      n += (size_t)snprintf(big + n, 32000 - n, c ? ",c%d" : "c%d", c);
    CHECK(sh(big) == 1);
    CHECK(strstr(out, "c1999 ") != NULL && strstr(out, "1 of 2000 columns exceed") != NULL);
    free(big);
  }
}

int main(void) {
  RUN_CASE(test_known_errors());
  RUN_CASE(test_interpolation());
  RUN_CASE(test_bad_input());
  RUN_CASE(test_nul_byte());
  RUN_CASE(test_cli());
  TEST_MAIN_END();
}
