/* optimize: the smallest (or largest) value of one parameter for which constraints on the
 * summary metrics hold, by bracketing and bisection on the sweep's workers. The feasible set
 * is taken to be an interval reaching the end of the range searched towards (a longer
 * berthing time vibrates less). Round 0 evaluates 5 points from the start of the range (lo
 * for smallest, hi for largest) to its end; the first feasible one and the infeasible one
 * before it bracket the answer; each next round cuts the bracket into 4 (3 new cases, run
 * together) until it is narrower than the tolerance. The points do not depend on -j. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study_internal.h"
#include "util/errors.h"
#include "util/output_file.h"

fmb_status fmbi_study_read_optimize(const fmbi_yaml *y, struct fy_node *root, struct fy_node *map,
                                    int line, fmb_study *st) {
  static const char *const keys[] = {"parameter", "find",        "range",
                                     "tolerance", "constraints", NULL};
  static const char *const ckeys[] = {"metric", "min", "max", NULL};
  fmb_study_optimize *o = &st->optimize;
  int kl = line, cl = line, n = 0;
  struct fy_node *v, *cs = NULL;
  char find[16] = "smallest";
  fmb_status s = fmbi_yaml_map(y, map, line, "optimize", "optimize");
  if (!s && (fmbi_yaml_get(root, "grid", &kl) || fmbi_yaml_get(root, "zip", &kl) ||
             fmbi_yaml_get(root, "random", &kl)))
    s = fmbi_yaml_fail(y, FMB_ERR_INPUT, kl, "optimize",
                       "a study either sweeps (grid:, zip:, random:) or optimizes, not both");
  if (!s)
    s = fmbi_yaml_check_keys(y, map, line, "optimize", keys);
  if (!s && !(s = fmbi_yaml_require(y, map, line, "optimize", "parameter", &v, &kl)))
    s = fmbi_yaml_string(y, v, kl, "optimize", "parameter", o->parameter, FMB_STUDY_PATH);
  if (!s && (v = fmbi_yaml_get(map, "find", &kl)) &&
      !(s = fmbi_yaml_string(y, v, kl, "optimize", "find", find, sizeof find)) &&
      strcmp(find, "smallest") && strcmp(find, "largest"))
    s = fmbi_yaml_fail(y, FMB_ERR_INPUT, kl, "optimize", "find must be smallest or largest");
  double r[2];
  if (!s && !(s = fmbi_yaml_require(y, map, line, "optimize", "range", &v, &kl)) &&
      !(s = fmbi_yaml_vec(y, v, kl, "optimize", "range", 2, r)) && !(r[1] > r[0]))
    s = fmbi_yaml_fail(y, FMB_ERR_INPUT, kl, "optimize", "range: [lo, hi] needs lo < hi");
  if (!s && !(s = fmbi_yaml_require(y, map, line, "optimize", "tolerance", &v, &kl)) &&
      !(s = fmbi_yaml_number(y, v, kl, "optimize", "tolerance", &o->tolerance)) &&
      !(o->tolerance > 0))
    s = fmbi_yaml_fail(y, FMB_ERR_INPUT, kl, "optimize", "tolerance must be > 0");
  if (!s && !(s = fmbi_yaml_require(y, map, line, "optimize", "constraints", &cs, &cl)))
    s = fmbi_yaml_seq(y, cs, cl, "optimize", "constraints", &n);
  if (!s && n < 1)
    s = fmbi_yaml_fail(y, FMB_ERR_INPUT, cl, "optimize", "constraints: give at least one");
  if (!s && !(o->constraints = calloc((size_t)n, sizeof *o->constraints)))
    s = fmbi_yaml_fail(y, FMB_ERR_NOMEM, cl, "optimize", "out of memory");
  for (int i = 0; !s && i < n; i++) {
    struct fy_node *c = fmbi_yaml_item(cs, i);
    fmb_study_constraint *k = &o->constraints[i];
    int il = fmbi_yaml_line(c, cl);
    if (!(s = fmbi_yaml_map(y, c, il, "constraints", "constraints[i]")))
      s = fmbi_yaml_check_keys(y, c, il, "constraints", ckeys);
    if (!s && !(s = fmbi_yaml_require(y, c, il, "constraints", "metric", &v, &kl)))
      s = fmbi_yaml_string(y, v, kl, "constraints", "metric", k->metric, FMB_STUDY_PATH);
    if (!s && (v = fmbi_yaml_get(c, "min", &kl)))
      k->has_min = 1, s = fmbi_yaml_number(y, v, kl, "constraints", "min", &k->min);
    if (!s && (v = fmbi_yaml_get(c, "max", &kl)))
      k->has_max = 1, s = fmbi_yaml_number(y, v, kl, "constraints", "max", &k->max);
    if (!s && !k->has_min && !k->has_max)
      s = fmbi_yaml_fail(y, FMB_ERR_INPUT, il, "constraints", "give min:, max: or both");
  }
  o->enabled = !s, o->largest = !strcmp(find, "largest"), o->lo = r[0], o->hi = r[1];
  o->n_constraints = n;
  return s;
}

/* 1 when the case's result meets every constraint; -1 when a metric is not in it. */
static int feasible(const fmb_study_optimize *o, const fmbi_study_result *r, char *bad, size_t n) {
  if (strcmp(r->status, "ok"))
    return 0; /* a failed case meets nothing */
  for (int i = 0; i < o->n_constraints; i++) {
    const fmb_study_constraint *c = &o->constraints[i];
    int m = 0;
    while (m < r->n && strcmp(r->key[m], c->metric))
      m++;
    if (m == r->n) {
      snprintf(bad, n, "%s", c->metric);
      return -1;
    }
    double v = strtod(r->val[m], NULL);
    if (!(v == v) || (c->has_max && !(v <= c->max)) || (c->has_min && !(v >= c->min)))
      return 0;
  }
  return 1;
}

#define MAX_EVALS 256

typedef struct opt_ctx {
  const fmb_study *st;
  const fmb_study_exec *ex;
  fmb_modal_share *share; /* the sweep's modal share (NULL: none) */
  int count, failed;
  char (*paths)[FMB_STUDY_PATH]; /* the fixed overrides' paths, then the parameter */
  char ids[MAX_EVALS][FMB_STUDY_ID], vals[MAX_EVALS][FMB_STUDY_TEXT]; /* the cases so far */
} opt_ctx;

/* Evaluate x[0..n-1] (ok[k]: 1 feasible, 0 not). */
static fmb_status evaluate(opt_ctx *c, const double *x, int n, int *ok, fmb_error *err) {
  const fmb_study *st = c->st;
  int per = st->n_fixed + 1;
  char vals[8 * (FMB_STUDY_MAX_FIXED + 1)][FMB_STUDY_TEXT];
  char(*ids)[FMB_STUDY_ID] = c->ids + c->count;
  fmbi_study_job jobs[8];
  if (c->count + n > MAX_EVALS)
    return fmb_errorf(err, FMB_ERR_INPUT, st->file, 0, "optimize",
                      "more than %d cases: the tolerance is too small for the range", MAX_EVALS);
  for (int k = 0; k < n; k++) {
    snprintf(ids[k], sizeof ids[k], "o%04d", c->count + k);
    for (int f = 0; f < st->n_fixed; f++)
      memcpy(vals[k * per + f], st->fixed_value[f], FMB_STUDY_TEXT);
    fmbi_study_number(x[k], vals[k * per + st->n_fixed], FMB_STUDY_TEXT);
    memcpy(c->vals[c->count + k], vals[k * per + st->n_fixed], FMB_STUDY_TEXT);
    jobs[k] = (fmbi_study_job){"", per, (const char(*)[FMB_STUDY_PATH])c->paths,
                               (const char(*)[FMB_STUDY_TEXT])vals[k * per]};
    memcpy(jobs[k].id, ids[k], FMB_STUDY_ID);
  }
  fmbi_study_result r;
  const char(*pp)[FMB_STUDY_PATH] = (const char(*)[FMB_STUDY_PATH])c->paths + st->n_fixed;
  fmb_status s = fmbi_study_write_cases(c->ex->dir, pp, 1, (const char(*)[FMB_STUDY_ID])c->ids,
                                        (const char(*)[FMB_STUDY_TEXT])c->vals, c->count + n, 0,
                                        err); /* every case so far */
  int failed = 0;
  if (!s)
    s = fmbi_study_exec_jobs(st, c->ex, c->share, jobs, n, &failed, err);
  c->failed += failed;
  c->count += n;
  for (int k = 0; !s && k < n; k++) {
    char bad[FMB_STUDY_PATH];
    fmbi_study_result_read(c->ex->dir, ids[k], &r);
    ok[k] = feasible(&st->optimize, &r, bad, sizeof bad);
    fmbi_study_result_free(&r);
    if (ok[k] < 0)
      s = fmb_errorf(err, FMB_ERR_INPUT, st->file, 0, "optimize",
                     "the constraint's metric '%s' is not in the run's summary (see a case's "
                     "row in summary.csv for the metrics there are)",
                     bad);
  }
  return s;
}

/* The answer: DIR/optimize.json. */
static fmb_status report(const opt_ctx *c, int found, double value, double other, int evals,
                         fmb_error *err) {
  const fmb_study_optimize *o = &c->st->optimize;
  char path[FMB_PATH_MAX], a[32], b[32];
  fmbi_study_path(path, sizeof path, c->ex->dir, "optimize.json", NULL);
  fmb_output out;
  fmb_status st = fmb_output_create(&out, path, "-o", err);
  if (st != FMB_OK)
    return st;
  FILE *fp = out.fp;
  fmbi_study_number(value, a, sizeof a);
  fmbi_study_number(other, b, sizeof b);
  fprintf(fp, "{\n  \"parameter\": \"%s\",\n  \"find\": \"%s\",\n  \"found\": %s,\n", o->parameter,
          o->largest ? "largest" : "smallest", found ? "true" : "false");
  if (found)
    fprintf(fp, "  \"value\": %s,\n  \"bracket\": {\"feasible\": %s, \"infeasible\": %s},\n", a, a,
            value == other ? "null" : b);
  fprintf(fp, "  \"tolerance\": %.17g,\n  \"cases\": %d,\n  \"constraints\": [", o->tolerance,
          evals);
  for (int i = 0; i < o->n_constraints; i++) {
    const fmb_study_constraint *k = &o->constraints[i];
    fprintf(fp, "%s{\"metric\": \"%s\"", i ? ", " : "", k->metric);
    if (k->has_min)
      fprintf(fp, ", \"min\": %.17g", k->min);
    if (k->has_max)
      fprintf(fp, ", \"max\": %.17g", k->max);
    fprintf(fp, "}");
  }
  fprintf(fp, "]\n}\n");
  return fmb_output_commit(&out, err);
}

/* The first feasible of ok[0..n-1], n if none. */
static int first_ok(const int *ok, int n) {
  int k = 0;
  while (k < n && !ok[k])
    k++;
  return k;
}

fmb_status fmbi_study_optimize_run(const fmb_study *st, const fmb_study_exec *ex,
                                   fmb_modal_share *share, int *n_failed, fmb_error *err) {
  const fmb_study_optimize *o = &st->optimize;
  opt_ctx *c = calloc(1, sizeof *c);
  char(*paths)[FMB_STUDY_PATH] = calloc((size_t)st->n_fixed + 1, sizeof *paths);
  if (!c || !paths)
    return free(c), free(paths), fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  c->st = st, c->ex = ex, c->share = share, c->paths = paths;
  for (int k = 0; k < st->n_fixed; k++)
    memcpy(paths[k], st->fixed_path[k], FMB_STUDY_PATH);
  memcpy(paths[st->n_fixed], o->parameter, FMB_STUDY_PATH);
  double start = o->largest ? o->hi : o->lo, end = o->largest ? o->lo : o->hi, x[5];
  int ok[5];
  for (int k = 0; k < 5; k++) /* round 0: the range in 4 */
    x[k] = k == 4 ? end : start + (end - start) * k / 4;
  fmb_status s = evaluate(c, x, 5, ok, err);
  int f = s ? 0 : first_ok(ok, 5), found = !s && f < 5;
  double a = found && f > 0 ? x[f - 1] : 0, b = found ? x[f] : 0; /* a infeasible, b feasible */
  while (!s && found && f > 0 && fabs(b - a) > o->tolerance) {
    double y[3];
    int oy[3];
    for (int k = 0; k < 3; k++)
      y[k] = a + (b - a) * (k + 1) / 4;
    if ((s = evaluate(c, y, 3, oy, err)))
      break;
    int g = first_ok(oy, 3);
    a = g > 0 ? y[g - 1] : a;
    b = g < 3 ? y[g] : b;
  }
  if (!s)
    s = report(c, found, b, f > 0 ? a : b, c->count, err);
  if (!s) {
    const char *dirs[1] = {ex->dir};
    s = fmbi_study_summarize_some(ex->dir, dirs, 1, 1, err);
  }
  *n_failed = c->failed;
  free(paths), free(c);
  return s;
}
