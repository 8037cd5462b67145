/* flexmb eval MODEL STATES.csv: generalized accelerations for given states. */
#define _POSIX_C_SOURCE 200809L /* getline */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "cli.h"
#include "flexmb/files.h"
#include "flexmb/fileio.h"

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

/* What a column of the states file gives: the time, a coordinate, its rate, a hinge torque,
 * or nothing (an output column of a run's CSV, read past). */
typedef enum { EV_T, EV_Y, EV_YD, EV_TAU, EV_SKIP } eval_use;

typedef struct {
  eval_use use;
  int iy;
} eval_col;

/* The columns the drivers add to a run's (src/capture/capture_run.c, src/mission/
 * mission_run.c): written by flexmb capture and missions, read past here. */
static const char *const driver_columns[] = {"phase",
                                             "contact_depth",
                                             "contact_force",
                                             "clearance_min",
                                             "energy_capture_loss",
                                             "target_x",
                                             "target_y",
                                             "target_z",
                                             "target_alpha",
                                             "target_beta",
                                             "target_gamma",
                                             "phi"};
#define N_DRIVER_COLUMNS (int)(sizeof driver_columns / sizeof driver_columns[0])

/* One evaluation's buffers, the meaning of every column of the states file and the fields of
 * the line being read (as many as it has: no fixed limit) */
typedef struct {
  const fmb_model *m;
  fmb_data *d;
  const char *path; /* the states file, for messages */
  int ny, ns;
  double *state, *ds, *tau;
  eval_col *col; /* [nc] */
  char **names;  /* [nc] the header's names, in hdr */
  char *hdr;
  int nc;
  char **f; /* [fcap] */
  int fcap;
  fmb_error err;
} eval_ctx;

/* The fields of line (split in place at commas, spaces around them trimmed) into e->f, grown
 * as needed. Returns the count, or -1 out of memory. */
static int split(eval_ctx *e, char *line) {
  int n = 0;
  for (char *s = line;; n++) {
    if (n == e->fcap) {
      int cap = e->fcap ? 2 * e->fcap : 64;
      char **nf = realloc(e->f, sizeof *nf * (size_t)cap);
      if (!nf)
        return -1;
      e->f = nf, e->fcap = cap;
    }
    char *c = strchr(s, ',');
    if (c)
      *c = '\0';
    char *end = s + strlen(s);
    while (end > s && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r' || end[-1] == '\n'))
      *--end = '\0';
    while (*s == ' ' || *s == '\t')
      s++;
    e->f[n] = s;
    if (!c)
      return n + 1;
    s = c + 1;
  }
}

/* The names a column may have, for "did you mean": the model's default output columns (t,
 * coordinates, rates, momentum, ..., tau_<revolute or prismatic coordinate>) and the drivers'. */
static const char *suggest_column(const fmb_model *m, const char *name) {
  int n = fmb_csv_columns(m, NULL, 0);
  char(*names)[FMB_NAME_MAX] = malloc(sizeof *names * (size_t)(n > 0 ? n : 1));
  const char **list = malloc(sizeof *list * (size_t)(n + N_DRIVER_COLUMNS + 1));
  static char pick[FMB_NAME_MAX];
  const char *near = NULL;
  if (names && list) {
    fmb_csv_columns(m, names, n);
    for (int k = 0; k < n; k++)
      list[k] = names[k];
    for (int k = 0; k < N_DRIVER_COLUMNS; k++)
      list[n + k] = driver_columns[k];
    list[n + N_DRIVER_COLUMNS] = NULL;
    near = fmb_suggest_list(name, list);
    if (near)
      near = strcpy(pick, near);
  }
  free(names);
  free(list);
  return near;
}

/* The use of column name: t, a coordinate, d<coordinate> (its rate), tau_<coordinate> (a
 * torque), or a column a run writes (read past); 0, or -1 for a name none of these. */
static int resolve_column(const fmb_model *m, const char *name, eval_col *c) {
  int iy, k, nq = fmb_model_nq(m);
  c->iy = -1;
  if (!strcmp(name, "t"))
    c->use = EV_T;
  else if ((k = fmb_model_find_state(m, name)) >= 0 && k < nq + fmb_model_ny(m))
    /* a state's name: a position (quat1_w ...) or a rate (omega1_x ...) */
    c->use = k < nq ? EV_Y : EV_YD, c->iy = k < nq ? k : k - nq;
  else if ((iy = fmb_model_find_coord(m, name)) >= 0 && fmb_model_coord_qidx(m, iy) >= 0)
    c->use = EV_Y, c->iy = fmb_model_coord_qidx(m, iy);
  else if (name[0] == 'd' && (iy = fmb_model_find_coord(m, name + 1)) >= 0)
    c->use = EV_YD, c->iy = iy;
  else if (!strncmp(name, "tau_", 4) && (iy = fmb_model_find_coord(m, name + 4)) >= 0)
    c->use = EV_TAU, c->iy = iy;
  else if (fmb_csv_column_known(m, name))
    c->use = EV_SKIP;
  else {
    for (int k = 0; k < N_DRIVER_COLUMNS; k++)
      if (!strcmp(name, driver_columns[k]))
        return c->use = EV_SKIP, 0;
    return -1;
  }
  return 0;
}

/* The use of column c of names (the header of path, at line) into *col: t, a coordinate, a
 * rate, a torque or a column a run writes, and not named before; else a located error. */
static fmb_status column_use(const fmb_model *m, const char *path, int line,
                             const char *const *names, int c, eval_col *col, fmb_error *err) {
  const char *name = names[c];
  if (resolve_column(m, name, col) != 0) {
    const char *near = suggest_column(m, name);
    return fmb_errorf(err, FMB_ERR_INPUT, path, line, name,
                      "unknown column '%s' (column %d): not t, a coordinate of the model, a "
                      "rate d<coord>, a torque tau_<coord> or a column flexmb run writes%s%s%s",
                      name, c + 1, near ? "; did you mean '" : "", near ? near : "",
                      near ? "'?" : "");
  }
  for (int k = 0; k < c; k++)
    if (!strcmp(names[k], name))
      return fmb_errorf(err, FMB_ERR_INPUT, path, line, name,
                        "column '%s' appears twice (columns %d and %d)", name, k + 1, c + 1);
  return FMB_OK;
}

fmb_status fmb_cli_columns_check(const fmb_model *m, const char *path, int line,
                                 const char *const *names, int n, fmb_error *err) {
  eval_col col;
  for (int c = 0; c < n; c++) {
    fmb_status st = column_use(m, path, line, names, c, &col, err);
    if (st)
      return st;
  }
  return FMB_OK;
}

/* The header's names (nc of them in e->f, in the line e->hdr) kept in e->names, and their
 * uses in e->col: each known, none twice. */
static fmb_status map_columns(eval_ctx *e, int nc, int lineno) {
  e->col = malloc(sizeof *e->col * (size_t)nc);
  e->names = malloc(sizeof *e->names * (size_t)nc);
  if (!e->col || !e->names)
    return fmb_errorf(&e->err, FMB_ERR_NOMEM, e->path, lineno, "", "out of memory (%d columns)",
                      nc);
  memcpy(e->names, e->f, sizeof *e->names * (size_t)nc);
  e->nc = nc;
  for (int c = 0; c < nc; c++) {
    fmb_status st =
        column_use(e->m, e->path, lineno, (const char *const *)e->names, c, &e->col[c], &e->err);
    if (st)
      return st;
  }
  return FMB_OK;
}

/* One row (lineno, k fields in e->f): the state and torques it gives (the rest 0), ÿ by eq.
 * 113, printed. */
static fmb_status eval_row(eval_ctx *e, int k, int lineno) {
  int ny = e->ny, nc = e->nc;
  if (k != nc)
    return fmb_errorf(&e->err, FMB_ERR_INPUT, e->path, lineno, "",
                      "expected %d values as in the header, found %d", nc, k);
  memset(e->state, 0, sizeof(double) * (size_t)e->ns);
  memset(e->tau, 0, sizeof(double) * (size_t)ny);
  double t = 0;
  for (int c = 0; c < nc; c++) {
    if (e->col[c].use == EV_SKIP)
      continue;
    char *end;
    double v = strtod(e->f[c], &end);
    if (end == e->f[c] || *end != '\0' || !isfinite(v))
      return fmb_errorf(&e->err, FMB_ERR_INPUT, e->path, lineno, "",
                        "column %d (%s): not a finite number: '%.40s'", c + 1, e->names[c],
                        e->f[c]);
    int iy = e->col[c].iy;
    if (e->col[c].use == EV_T)
      t = v;
    else if (e->col[c].use == EV_TAU)
      e->tau[iy] = v;
    else if (e->col[c].use == EV_YD)
      e->state[fmb_model_nq(e->m) + iy] = v;
    else
      e->state[iy] = v;
  }
  fmb_status st = fmb_forward(e->m, e->d, t, e->state, e->ds, &e->err);
  if (st != FMB_OK) {
    fmb_error_append(&e->err, " (states %s:%d)", e->path, lineno);
    return st;
  }
  for (int i = 0; i < ny; i++)
    printf(i ? ",%.17g" : "%.17g", e->ds[fmb_model_nq(e->m) + i]);
  printf("\n");
  return FMB_OK;
}

/* The next line of fp into *line (its end of line kept), refused when it holds a NUL byte
 * (the rest of the line would else be lost). 1 for a line, 0 at the end, -1 with e->err. */
static int next_line(eval_ctx *e, FILE *fp, char **line, size_t *cap, int lineno) {
  errno = 0;
  ssize_t len = getline(line, cap, fp);
  if (len < 0) {
    if (ferror(fp) || errno == ENOMEM) {
      fmb_errorf(&e->err, errno == ENOMEM ? FMB_ERR_NOMEM : FMB_ERR_IO, e->path,
                 lineno > 1 ? lineno : 0, "", /* at the first line: the file as a whole */
                 "cannot read the states file: %s", strerror(errno));
      return -1;
    }
    return 0;
  }
  size_t n = strlen(*line);
  if (n != (size_t)len) {
    fmb_errorf(&e->err, FMB_ERR_INPUT, e->path, lineno, "",
               "a NUL byte at character %zu: not a text CSV file", n + 1);
    return -1;
  }
  return 1;
}

static int blank_or_comment(const char *s) {
  s += strspn(s, " \t\r\n");
  return *s == '\0' || *s == '#';
}

/* The states file: its header (after blank and '#' lines), then a row of dd<coord> per row. */
static fmb_status eval_file(eval_ctx *e, FILE *fp) {
  char *line = NULL;
  size_t cap = 0;
  int lineno = 0, r;
  fmb_status st = FMB_OK;
  while ((r = next_line(e, fp, &line, &cap, lineno + 1)) > 0 && (++lineno, blank_or_comment(line)))
    ;
  if (r < 0)
    st = e->err.status;
  else if (r == 0)
    st = fmb_errorf(&e->err, FMB_ERR_INPUT, e->path, lineno + 1, "",
                    "empty states file: no header row");
  int k = st == FMB_OK ? split(e, line) : 0;
  e->hdr = line; /* the header's names stay in it */
  line = NULL, cap = 0;
  if (k < 0)
    st = fmb_errorf(&e->err, FMB_ERR_NOMEM, e->path, lineno, "", "out of memory");
  if (st == FMB_OK)
    st = map_columns(e, k, lineno);
  if (st == FMB_OK)
    for (int i = 0; i < e->ny; i++)
      printf(i ? ",d%s" : "d%s", fmb_model_state_name(e->m, fmb_model_nq(e->m) + i));
  if (st == FMB_OK)
    printf("\n");
  while (st == FMB_OK && (r = next_line(e, fp, &line, &cap, lineno + 1)) > 0) {
    lineno++;
    if (blank_or_comment(line))
      continue;
    if ((k = split(e, line)) < 0)
      st = fmb_errorf(&e->err, FMB_ERR_NOMEM, e->path, lineno, "", "out of memory");
    else
      st = eval_row(e, k, lineno);
  }
  if (st == FMB_OK && r < 0)
    st = e->err.status;
  free(line);
  return st;
}

static void eval_usage(FILE *fp) {
  fprintf(fp,
          "usage: flexmb eval MODEL.yaml STATES.csv\n\n"
          "MODEL.yaml is a model file (format: flexmb-model; a scenario names its model with\n"
          "model:). STATES.csv has a header row naming columns: generalized coordinates\n"
          "(theta1, x1, a2_1, ...), rates with a leading d (dtheta1, ...), and optionally\n"
          "hinge torques tau_<coord> (N m) and t; any number of them. Missing coordinates\n"
          "and rates are 0. The other columns flexmb run and flexmb capture write (momentum_*,\n"
          "energy_*, ee_*, tipN_y, phase, contact_*, target_*, ...) are read past, so a run's\n"
          "CSV is a states file; any other name is an error. Blank lines and lines starting\n"
          "with '#' are skipped. For each row, prints a CSV row of the generalized\n"
          "accelerations dd<coord> (eq. 113), with full double precision.\n"
          "\n"
          "exit codes: 0 success, 2 bad input (file:line), 3 numerical failure, 4 I/O error\n"
          "(a file that cannot be read, or the output not written, with errno's text),\n"
          "5 out of memory\n");
}

/* The model and its data, then eval_file. Returns the exit code. */
static int eval_model(const char *model, const char *states) {
  fmb_error err, *warn = NULL;
  int nw = 0;
  fmb_model *m = fmb_model_load_warn(model, &err, &warn, &nw);
  for (int i = 0; i < nw; i++) { /* the model reader's (a URDF's ignored elements, ...) */
    char buf[2048];
    fprintf(stderr, "flexmb: warning: %s\n", fmb_error_format(&warn[i], buf, sizeof buf));
  }
  free(warn);
  if (!m)
    return fmb_cli_report(&err);
  FILE *fp = fmb_input_fopen(states, FMB_INPUT_MAX_TRACE, "the states file", &err);
  if (!fp) {
    fmb_model_free(m);
    return fmb_cli_report(&err);
  }
  eval_ctx e;
  memset(&e, 0, sizeof e);
  e.m = m, e.path = states;
  e.ny = fmb_model_ny(m), e.ns = fmb_model_nstate(m);
  int n = fmb_model_nbody(m);
  e.state = calloc((size_t)e.ns, sizeof(double)), e.ds = calloc((size_t)e.ns, sizeof(double));
  e.tau = calloc((size_t)e.ny, sizeof(double));
  double *wr = calloc(6 * (size_t)n, sizeof(double));
  e.d = fmb_data_create(m, NULL, &err);
  int rc;
  if (!e.d)
    rc = fmb_cli_report(&err);
  else if (!e.state || !e.ds || !e.tau || !wr)
    rc = fmb_cli_nomem("eval", "the state buffers");
  else {
    eval_inputs_t ei = {e.tau, wr, e.ny, n};
    fmb_data_set_input(e.d, const_inputs, &ei);
    rc = eval_file(&e, fp) == FMB_OK ? 0 : fmb_cli_report(&e.err);
  }
  fclose(fp);
  free(e.state);
  free(e.ds);
  free(e.tau);
  free(wr);
  free(e.col);
  free(e.names);
  free(e.hdr);
  free(e.f);
  fmb_data_free(e.d);
  fmb_model_free(m);
  return rc;
}

/* flexmb eval MODEL STATES.csv: the command line, the model file's format, then eval_model */
int fmb_cli_eval(int argc, char **argv) {
  static const fmb_cli_opt defs[] = {{"--help", "-h", FMB_CLI_FLAG}};
  const char *files[2] = {NULL, NULL};
  int nfiles = 0;
  for (int i = 1; i < argc; i++) {
    int k;
    const char *v;
    int rc = fmb_cli_next_arg("eval", defs, 1, argc, argv, &i, &k, &v);
    if (rc)
      return rc;
    if (k == 0) {
      eval_usage(stdout);
      return 0;
    }
    if (nfiles == 2) {
      fprintf(stderr,
              "flexmb eval: unexpected argument '%s' (flexmb eval MODEL.yaml "
              "STATES.csv)\n",
              v);
      return 2;
    }
    files[nfiles++] = v;
  }
  if (nfiles < 2) {
    fprintf(stderr, "flexmb eval: %s (flexmb eval MODEL.yaml STATES.csv; see --help)\n",
            nfiles ? "no states file given" : "no model and no states file given");
    return 2;
  }
  fmb_file_info info;
  fmb_file_kind(files[0], &info);
  int rc = fmb_cli_file_expect("eval", files[0], &info, FMB_FILE_MODEL, NULL);
  return rc ? rc : eval_model(files[0], files[1]);
}
