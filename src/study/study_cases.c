/* The cases of a study: grid: (lists, range, linspace), zip: (lists of one length, taken
 * together) and random: (a Monte Carlo design with a seed) are axes; the cases are every
 * combination of one row of each axis, the first axis written varying slowest. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study_internal.h"
#include "util/errors.h"
#include "util/random.h"

#define MAX_AXES 32
#define MAX_CASES 10000000

/* An axis: rows of values of its parameters (columns first..first+cols-1 of the study). */
typedef struct axis {
  int first, cols, rows;
  char (*v)[FMB_STUDY_TEXT]; /* [rows * cols] */
} axis;

typedef struct expand_ctx {
  const fmbi_yaml *y;
  fmb_study *st;
  int n_axes;
  axis ax[MAX_AXES];
} expand_ctx;

void fmbi_study_number(double v, char *buf, size_t n) {
  snprintf(buf, n, "%.15g", v);
  if (strtod(buf, NULL) != v)
    snprintf(buf, n, "%.17g", v);
}

/* A new parameter column named by the key of p; its index. */
static int add_param(expand_ctx *c, struct fy_node_pair *p, int line, fmb_status *s) {
  fmb_study *st = c->st;
  char(*np)[FMB_STUDY_PATH] = realloc(st->params, (size_t)(st->n_params + 1) * sizeof *np);
  if (!np) {
    *s = fmbi_yaml_fail(c->y, FMB_ERR_NOMEM, line, "", "out of memory");
    return -1;
  }
  st->params = np;
  size_t len = 0;
  const char *k = fy_node_get_scalar(fy_node_pair_key(p), &len);
  if (!k || len == 0 || len >= FMB_STUDY_PATH) {
    *s = fmbi_yaml_fail(c->y, FMB_ERR_INPUT, line, "",
                        "a parameter is a field path (at most %d "
                        "characters)",
                        FMB_STUDY_PATH - 1);
    return -1;
  }
  snprintf(np[st->n_params], FMB_STUDY_PATH, "%.*s", (int)len, k);
  for (int i = 0; i < st->n_params; i++)
    if (!strcmp(np[i], np[st->n_params])) {
      *s = fmbi_yaml_fail(c->y, FMB_ERR_INPUT, line, np[i], "the parameter is given twice");
      return -1;
    }
  *s = FMB_OK;
  return st->n_params++;
}

static axis *new_axis(expand_ctx *c, int first, int cols, int rows, int line, fmb_status *s) {
  if (c->n_axes == MAX_AXES || rows <= 0) {
    *s = fmbi_yaml_fail(c->y, FMB_ERR_INPUT, line, "",
                        rows <= 0 ? "a parameter has no values" : "too many parameters");
    return NULL;
  }
  axis *a = &c->ax[c->n_axes];
  a->v = calloc((size_t)rows * (size_t)cols, sizeof *a->v);
  if (!a->v) {
    *s = fmbi_yaml_fail(c->y, FMB_ERR_NOMEM, line, "", "out of memory");
    return NULL;
  }
  a->first = first, a->cols = cols, a->rows = rows;
  c->n_axes++;
  *s = FMB_OK;
  return a;
}

/* The numbers of a {range: [start, stop, step]} or {linspace: [a, b, n]} mapping. */
static fmb_status read_spaced(expand_ctx *c, struct fy_node *map, int line, const char *where,
                              int idx) {
  const fmbi_yaml *y = c->y;
  static const char *const keys[] = {"range", "linspace", NULL};
  fmb_status s = fmbi_yaml_check_keys(y, map, line, where, keys);
  if (s || fy_node_mapping_item_count(map) != 1)
    return s ? s
             : fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                              "give one of range: [start, stop, step] or linspace: [a, b, n]");
  int kl;
  struct fy_node *r = fmbi_yaml_get(map, "range", &kl), *l = fmbi_yaml_get(map, "linspace", &kl);
  double v[3];
  if ((s = fmbi_yaml_vec(y, r ? r : l, kl, where, r ? "range" : "linspace", 3, v)))
    return s;
  int n;
  if (r) {
    if (!(v[2] != 0) || (v[1] - v[0]) / v[2] < 0 || (v[1] - v[0]) / v[2] > MAX_CASES)
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, kl, where,
                            "range: [start, stop, step] needs a step that goes from start to stop");
    n = (int)floor((v[1] - v[0]) / v[2] + 1e-9) + 1;
  } else {
    n = (int)v[2];
    if (v[2] != n || n < 1 || n > MAX_CASES)
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, kl, where,
                            "linspace: [a, b, n] needs a whole number n >= 1, got %g", v[2]);
  }
  axis *a = new_axis(c, idx, 1, n, kl, &s);
  for (int i = 0; a && i < n; i++) /* linspace: a + (b - a) i / (n - 1) ends at b exactly */
    fmbi_study_number(r        ? v[0] + i * v[2]
                      : n == 1 ? v[0]
                               : v[0] + (v[1] - v[0]) * i / (n - 1),
                      a->v[i], FMB_STUDY_TEXT);
  return s;
}

/* A list of scalars as one column of a (rows already sized). */
static fmb_status read_list(expand_ctx *c, struct fy_node *seq, int line, const char *where,
                            axis *a, int col) {
  for (int i = 0; i < a->rows; i++) {
    struct fy_node *it = fmbi_yaml_item(seq, i);
    fmb_status s = fmbi_study_scalar(c->y, it, fmbi_yaml_line(it, line), where,
                                     a->v[(size_t)i * a->cols + col]);
    if (s)
      return s;
  }
  return FMB_OK;
}

static fmb_status read_grid(expand_ctx *c, struct fy_node *map, int line) {
  fmb_status s = fmbi_yaml_map(c->y, map, line, "grid", "grid");
  void *it = NULL;
  struct fy_node_pair *p;
  while (!s && (p = fy_node_mapping_iterate(map, &it))) {
    int kl = fmbi_yaml_line(fy_node_pair_key(p), line);
    int idx = add_param(c, p, kl, &s);
    struct fy_node *v = fy_node_pair_value(p);
    const char *where = idx >= 0 ? c->st->params[idx] : "";
    if (s)
      break;
    if (v && fy_node_is_mapping(v)) {
      s = read_spaced(c, v, kl, where, idx);
    } else {
      int n = 0;
      if (!(s = fmbi_yaml_seq(c->y, v, kl, where, where, &n))) {
        axis *a = new_axis(c, idx, 1, n, kl, &s);
        if (a)
          s = read_list(c, v, kl, where, a, 0);
      }
    }
  }
  return s;
}

static fmb_status read_zip(expand_ctx *c, struct fy_node *map, int line) {
  fmb_status s = fmbi_yaml_map(c->y, map, line, "zip", "zip");
  int rows = -1, first = c->st->n_params, cols = s ? 0 : fy_node_mapping_item_count(map);
  void *it = NULL;
  struct fy_node_pair *p;
  while (!s && (p = fy_node_mapping_iterate(map, &it))) { /* the columns and their length */
    int kl = fmbi_yaml_line(fy_node_pair_key(p), line), n = 0;
    int idx = add_param(c, p, kl, &s);
    if (!s)
      s = fmbi_yaml_seq(c->y, fy_node_pair_value(p), kl, c->st->params[idx], "zip", &n);
    if (!s && rows >= 0 && n != rows)
      s = fmbi_yaml_fail(c->y, FMB_ERR_INPUT, kl, c->st->params[idx],
                         "zip: every list has the same length (%d), this one has %d", rows, n);
    rows = n;
  }
  axis *a = s ? NULL : new_axis(c, first, cols, rows, line, &s);
  it = NULL;
  for (int col = 0; a && !s && (p = fy_node_mapping_iterate(map, &it)); col++)
    s = read_list(c, fy_node_pair_value(p), fmbi_yaml_line(fy_node_pair_key(p), line),
                  c->st->params[first + col], a, col);
  return s;
}

/* ---------------------------------------------------------------------------------------
 * The random design: splitmix64 (util/random.h) from the seed; uniform doubles
 * from the top 53 bits; normals by Box-Muller; log-uniform as exp of a uniform log.
 * ------------------------------------------------------------------------------------- */

static double uniform01(uint64_t *x) { /* in [0, 1) */
  return (double)(fmbi_splitmix64(x) >> 11) * 0x1.0p-53;
}

typedef enum { DIST_UNIFORM, DIST_NORMAL, DIST_LOG_UNIFORM } dist_kind;

static double draw(uint64_t *x, dist_kind k, const double *p) {
  double u = uniform01(x);
  if (k == DIST_UNIFORM)
    return p[0] + (p[1] - p[0]) * u;
  if (k == DIST_LOG_UNIFORM)
    return exp(log(p[0]) + (log(p[1]) - log(p[0])) * u);
  double u2 = uniform01(x); /* Box-Muller: sqrt(-2 ln(1 - u)) cos(2 pi u2) is N(0, 1) */
  return p[0] + p[1] * sqrt(-2 * log(1 - u)) * cos(2 * 3.14159265358979323846 * u2);
}

/* One distribution {uniform: [a, b]}, {normal: [mean, sd]}, {log_uniform: [a, b]}. */
static fmb_status read_dist(const fmbi_yaml *y, struct fy_node *map, int line, const char *where,
                            dist_kind *k, double *p) {
  static const char *const keys[] = {"uniform", "normal", "log_uniform", NULL};
  fmb_status s = fmbi_yaml_map(y, map, line, where, where);
  if (!s)
    s = fmbi_yaml_check_keys(y, map, line, where, keys);
  if (!s && fy_node_mapping_item_count(map) != 1)
    s = fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                       "give one of uniform: [a, b], normal: [mean, sd], log_uniform: [a, b]");
  for (int i = 0; !s && i < 3; i++) {
    int kl;
    struct fy_node *v = fmbi_yaml_get(map, keys[i], &kl);
    if (!v)
      continue;
    *k = (dist_kind)i;
    if ((s = fmbi_yaml_vec(y, v, kl, where, keys[i], 2, p)))
      break;
    if ((i != DIST_NORMAL && !(p[1] > p[0])) || (i == DIST_NORMAL && !(p[1] >= 0)) ||
        (i == DIST_LOG_UNIFORM && !(p[0] > 0)))
      s = fmbi_yaml_fail(y, FMB_ERR_INPUT, kl, where, "%s needs %s, got [%g, %g]", keys[i],
                         i == DIST_NORMAL        ? "sd >= 0"
                         : i == DIST_LOG_UNIFORM ? "0 < a < b"
                                                 : "a < b",
                         p[0], p[1]);
  }
  return s;
}

/* random: {seed: S, samples: N, params: {PATH: distribution, ...}}: sample i draws each
 * parameter in the order written from one stream seeded by S. */
static fmb_status read_random(expand_ctx *c, struct fy_node *map, int line) {
  const fmbi_yaml *y = c->y;
  static const char *const keys[] = {"seed", "samples", "params", NULL};
  fmb_status s = fmbi_yaml_map(y, map, line, "random", "random");
  struct fy_node *n, *pm = NULL;
  int kl = line, pl = line;
  long seed = 0, samples = 0;
  if (!s)
    s = fmbi_yaml_check_keys(y, map, line, "random", keys);
  if (!s && !(s = fmbi_yaml_require(y, map, line, "random", "seed", &n, &kl)))
    s = fmbi_yaml_int(y, n, kl, "random", "seed", &seed);
  if (!s && !(s = fmbi_yaml_require(y, map, line, "random", "samples", &n, &kl)))
    s = fmbi_yaml_int(y, n, kl, "random", "samples", &samples);
  if (!s && (samples < 1 || samples > MAX_CASES))
    s = fmbi_yaml_fail(y, FMB_ERR_INPUT, kl, "random", "samples must be 1 to %d", MAX_CASES);
  if (!s && !(s = fmbi_yaml_require(y, map, line, "random", "params", &pm, &pl)))
    s = fmbi_yaml_map(y, pm, pl, "random", "params");
  int cols = s ? 0 : fy_node_mapping_item_count(pm), first = c->st->n_params;
  dist_kind kind[MAX_AXES];
  double par[MAX_AXES][2];
  void *it = NULL;
  struct fy_node_pair *p;
  for (int col = 0; !s && (p = fy_node_mapping_iterate(pm, &it)); col++) {
    int ml = fmbi_yaml_line(fy_node_pair_key(p), pl);
    int idx = add_param(c, p, ml, &s);
    if (!s && col >= MAX_AXES)
      s = fmbi_yaml_fail(y, FMB_ERR_INPUT, ml, "random", "at most %d parameters", MAX_AXES);
    if (!s)
      s = read_dist(y, fy_node_pair_value(p), ml, c->st->params[idx], &kind[col], par[col]);
  }
  axis *a = s ? NULL : new_axis(c, first, cols, (int)samples, line, &s);
  uint64_t x = (uint64_t)seed;
  for (int i = 0; a && i < a->rows; i++)
    for (int col = 0; col < cols; col++)
      fmbi_study_number(draw(&x, kind[col], par[col]), a->v[(size_t)i * cols + col],
                        FMB_STUDY_TEXT);
  return s;
}

/* The product of the axes into st->values. */
static fmb_status combine(expand_ctx *c, int line) {
  fmb_study *st = c->st;
  double total = 1;
  for (int k = 0; k < c->n_axes; k++)
    total *= c->ax[k].rows;
  if (c->n_axes == 0 || total > MAX_CASES)
    return fmbi_yaml_fail(c->y, FMB_ERR_INPUT, line, "",
                          c->n_axes ? "the study has more than %d cases"
                                    : "a study needs grid:, zip:, random: or optimize:",
                          MAX_CASES);
  st->n_cases = (int)total;
  st->values = calloc((size_t)st->n_cases * (size_t)st->n_params, sizeof *st->values);
  if (!st->values)
    return fmbi_yaml_fail(c->y, FMB_ERR_NOMEM, line, "", "out of memory");
  for (int i = 0; i < st->n_cases; i++) {
    int rest = i;
    for (int k = c->n_axes - 1; k >= 0; k--) { /* the last axis varies fastest */
      const axis *a = &c->ax[k];
      int row = rest % a->rows;
      rest /= a->rows;
      for (int col = 0; col < a->cols; col++)
        memcpy(st->values[(size_t)i * st->n_params + a->first + col],
               a->v[(size_t)row * a->cols + col], FMB_STUDY_TEXT);
    }
  }
  return FMB_OK;
}

fmb_status fmbi_study_expand(const fmbi_yaml *y, struct fy_node *root, fmb_study *st) {
  expand_ctx c;
  memset(&c, 0, sizeof c);
  c.y = y, c.st = st;
  fmb_status s = FMB_OK;
  int line;
  struct fy_node *n;
  if ((n = fmbi_yaml_get(root, "grid", &line)))
    s = read_grid(&c, n, line);
  if (!s && (n = fmbi_yaml_get(root, "zip", &line)))
    s = read_zip(&c, n, line);
  if (!s && (n = fmbi_yaml_get(root, "random", &line)))
    s = read_random(&c, n, line);
  if (!s)
    s = combine(&c, fmbi_yaml_line(root, 1));
  for (int k = 0; k < c.n_axes; k++)
    free(c.ax[k].v);
  return s;
}

void fmb_study_free(fmb_study *st) {
  if (!st)
    return;
  free(st->fixed_path);
  free(st->fixed_value);
  free(st->params);
  free(st->values);
  free(st->optimize.constraints);
  free(st);
}

void fmb_study_case_id(const fmb_study *st, int i, char *id, size_t n) {
  int w = 4;
  for (int m = 10000; m <= st->n_cases - 1; m *= 10)
    w++;
  snprintf(id, n, "c%0*d", w, i);
}
