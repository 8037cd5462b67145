/* flexmb eval MODEL STATES.csv: generalized accelerations for given states. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "flexmb/files.h"

typedef struct {
  const double *tau; /* [ny] */
  const double *wrench;
  int ny, n;
} eval_inputs_t;

static int const_inputs(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)state;
  eval_inputs_t *e = user;
  memcpy(tau, e->tau, sizeof(double) * (size_t)e->ny);
  memcpy(wrench, e->wrench, sizeof(double) * 6 * (size_t)e->n);
  return 0;
}

static int split(char *line, char **f, int max) {
  int n = 0;
  char *s = line;
  while (n < max) {
    f[n++] = s;
    char *c = strchr(s, ',');
    if (!c)
      break;
    *c = '\0';
    s = c + 1;
  }
  for (int i = 0; i < n; i++) {
    char *e = f[i] + strlen(f[i]);
    while (e > f[i] && (e[-1] == '\n' || e[-1] == '\r' || e[-1] == ' '))
      *--e = '\0';
    while (*f[i] == ' ')
      f[i]++;
  }
  return n;
}

enum { EVAL_MAX_COLS = 1024 };

/* One evaluation's buffers and the meaning of every column of the states file */
typedef struct {
  const fmb_model *m;
  fmb_data *d;
  const char *path; /* the states file, for messages */
  int ny, ns;
  double *state, *ds, *tau;
  int map[EVAL_MAX_COLS]; /* column -> -1 (t), coordinate, 100000 + rate, 200000 + torque */
  int nc;
} eval_ctx;

/* The header's names: t, a coordinate, d<coordinate> (its rate) or tau_<coordinate>. Returns 0
 * or the exit code. */
static int map_columns(eval_ctx *e, char **f, int nc) {
  e->nc = nc;
  for (int c = 0; c < nc; c++) {
    int iy;
    int k = fmb_model_find_state(e->m, f[c]), nq = fmb_model_nq(e->m);
    if (!strcmp(f[c], "t"))
      e->map[c] = -1;
    else if (k >= 0 && k < nq + e->ny) /* a position (quat1_w ...) or a rate (omega1_x ...) */
      e->map[c] = k < nq ? k : 100000 + k - nq;
    else if ((iy = fmb_model_find_coord(e->m, f[c])) >= 0 && fmb_model_coord_qidx(e->m, iy) >= 0)
      e->map[c] = iy;
    else if (f[c][0] == 'd' && (iy = fmb_model_find_coord(e->m, f[c] + 1)) >= 0)
      e->map[c] = 100000 + iy;
    else if (!strncmp(f[c], "tau_", 4) && (iy = fmb_model_find_coord(e->m, f[c] + 4)) >= 0)
      e->map[c] = 200000 + iy;
    else {
      fprintf(stderr, "flexmb: %s:1: unknown column '%s'\n", e->path, f[c]);
      return 2;
    }
  }
  return 0;
}

/* One row (lineno): the state and torques it gives (the rest 0), ÿ by eq. 113, printed.
 * Returns 0 or the exit code. */
static int eval_row(eval_ctx *e, char **f, int k, int lineno) {
  int ny = e->ny, nc = e->nc;
  if (k != nc) {
    fprintf(stderr, "flexmb: %s:%d: expected %d values, found %d\n", e->path, lineno, nc, k);
    return 2;
  }
  memset(e->state, 0, sizeof(double) * (size_t)e->ns);
  memset(e->tau, 0, sizeof(double) * (size_t)ny);
  double t = 0;
  for (int c = 0; c < nc; c++) {
    char *end;
    double v = strtod(f[c], &end);
    if (end == f[c] || *end != '\0' || !isfinite(v)) {
      fprintf(stderr, "flexmb: %s:%d: column '%d': not a finite number: '%s'\n", e->path, lineno,
              c + 1, f[c]);
      return 2;
    }
    if (e->map[c] == -1)
      t = v;
    else if (e->map[c] >= 200000)
      e->tau[e->map[c] - 200000] = v;
    else if (e->map[c] >= 100000)
      e->state[fmb_model_nq(e->m) + e->map[c] - 100000] = v;
    else
      e->state[e->map[c]] = v;
  }
  fmb_error err;
  fmb_state_normalize_quats(e->m, e->state); /* a quaternion not given: the identity */
  if (fmb_forward(e->m, e->d, t, e->state, e->ds, &err) != FMB_OK)
    return fmb_cli_report(&err);
  for (int i = 0; i < ny; i++)
    printf(i ? ",%.17g" : "%.17g", e->ds[fmb_model_nq(e->m) + i]);
  printf("\n");
  return 0;
}

/* The states file: its header, then a row of dd<coord> per row. Returns 0 or the exit code. */
static int eval_file(eval_ctx *e, FILE *fp) {
  static char line[1 << 16], *f[EVAL_MAX_COLS];
  if (!fgets(line, sizeof line, fp)) {
    fprintf(stderr, "flexmb: %s:1: empty states file\n", e->path);
    return 2;
  }
  int rc = map_columns(e, f, split(line, f, EVAL_MAX_COLS));
  if (rc)
    return rc;
  for (int i = 0; i < e->ny; i++) /* d + the rate's name: ddtheta1, domega1_x */
    printf(i ? ",d%s" : "d%s", fmb_model_state_name(e->m, fmb_model_nq(e->m) + i));
  printf("\n");
  int lineno = 1;
  while (fgets(line, sizeof line, fp)) {
    lineno++;
    if (line[0] == '\n' || line[0] == '\0')
      continue;
    if ((rc = eval_row(e, f, split(line, f, EVAL_MAX_COLS), lineno)))
      return rc;
  }
  return 0;
}

/* flexmb eval MODEL STATES.csv: the model and its data, then eval_file */
int fmb_cli_eval(int argc, char **argv) {
  if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    printf("usage: flexmb eval MODEL.yaml STATES.csv\n\n"
           "STATES.csv has a header row naming columns: generalized coordinates (theta1, x1,\n"
           "a2_1, ...), rates with a leading d (dtheta1, ...), and optionally hinge torques\n"
           "tau_<coord> (N m) and t. Missing coordinates and rates are 0. For each row,\n"
           "prints a CSV row of the generalized accelerations dd<coord> (eq. 113), with\n"
           "full double precision.\n");
    return 0;
  }
  if (argc != 3) {
    fprintf(stderr, "usage: flexmb eval MODEL.yaml STATES.csv\n");
    return 2;
  }
  fmb_error err;
  fmb_model *m = fmb_model_load(argv[1], &err);
  if (!m)
    return fmb_cli_report(&err);
  FILE *fp = fopen(argv[2], "r");
  if (!fp) {
    fprintf(stderr, "flexmb: %s: cannot open the states file\n", argv[2]);
    fmb_model_free(m);
    return 4;
  }
  static eval_ctx e;
  memset(&e, 0, sizeof e);
  e.m = m, e.path = argv[2];
  e.ny = fmb_model_ny(m), e.ns = fmb_model_nstate(m);
  int n = fmb_model_nbody(m);
  e.state = calloc((size_t)e.ns, sizeof(double)), e.ds = calloc((size_t)e.ns, sizeof(double));
  e.tau = calloc((size_t)e.ny, sizeof(double));
  double *wr = calloc(6 * (size_t)n, sizeof(double));
  e.d = fmb_data_create(m, NULL, &err);
  int rc = 5;
  if (e.state && e.ds && e.tau && wr && e.d) {
    eval_inputs_t ei = {e.tau, wr, e.ny, n};
    fmb_data_set_input(e.d, const_inputs, &ei);
    rc = eval_file(&e, fp);
  }
  fclose(fp);
  free(e.state);
  free(e.ds);
  free(e.tau);
  free(wr);
  fmb_data_free(e.d);
  fmb_model_free(m);
  return rc;
}
