/* Scenario files (docs/file_formats.md): a model, run settings, initial state and input
 * signals. Names in the file are resolved against the compiled model's accessors. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "io/csv.h"
#include "io/environment_file.h"
#include "io/input_files.h"
#include "io/sensors_read.h"
#include "io/load_options.h"
#include "io/actuators_file.h"
#include "io/scenario_read.h"
#include "io/yaml_fields.h"
#include "io/yaml_read.h"
#include "util/bounds.h"
#include "util/errors.h"
#include "util/input_file.h"
#include "util/suggest.h"

/* The top level of a scenario, in the order docs/file_formats.md lists it. */
static const char *const solvers[] = {"gauss", "cholesky", "tree", NULL};
static const char *const assemblies[] = {"composite", "jourdain", "articulated", NULL};
static const fmbi_field scenario_fields[] = {
    FMB_SECTION("format", "flexmb-scenario"),
    FMB_SECTION("version", "1"),
    FMB_SECTION("model", "the model file, relative to this file"),
    FMB_NUMBER(fmb_scenario, "t_final", t_final,
               FMB_FIELD_REQUIRED | FMB_FIELD_POSITIVE | FMB_FIELD_SIGN_FIRST, FMB_BOUND_TIME, "s",
               "the end of the run"),
    FMB_NUMBER(fmb_scenario, "dt", dt, FMB_FIELD_REQUIRED | FMB_FIELD_POSITIVE, 0, "s",
               "the step, at most t_final"),
    FMB_SECTION("integrator", "gill (default) | rk4 | the SUNDIALS integrators"),
    FMB_NUMBER(fmb_scenario, "rtol", rtol, FMB_FIELD_POSITIVE | FMB_FIELD_FINITE, 0, "",
               "relative tolerance of the adaptive integrators (default 1e-8)"),
    FMB_NUMBER(fmb_scenario, "atol", atol, FMB_FIELD_POSITIVE | FMB_FIELD_FINITE, 0, "",
               "absolute tolerance of the adaptive integrators (default 1e-10)"),
    FMB_CHOICE("solver", FMB_FIELD_OR, solvers, 32, "gauss | cholesky | tree"),
    FMB_CHOICE("assembly", FMB_FIELD_OR, assemblies, 32,
               "articulated (default) | composite | jourdain"),
    FMB_NUMBER(fmb_scenario, "refine_epsilon", options.refine_eps, FMB_FIELD_POSITIVE, 0, "",
               "the threshold of the Gauss solve's iterative refinement"),
    FMB_INT(fmb_scenario, "refine_max_iterations", options.refine_max_iter, 0, 1,
            FMB_BOUND_ITERATIONS,
            "a refinement that has not converged in a few iterations does not converge",
            "the refinement's iteration cap"),
    FMB_INT(fmb_scenario, "output_every", output_every, 0, 1, 0, NULL,
            "a row every k steps (default 1)"),
    FMB_SECTION("columns", "the output columns (default: all)"),
    FMB_SECTION("initial", "coordinates and rates by name"),
    FMB_SECTION("inputs", "signals on hinges and bodies"),
    FMB_SECTION("prescribed", "coordinates whose motion is imposed"),
    FMB_SECTION("actuators", "the actuators' held commands by name (actuators_file.c)"),
    FMB_SECTION("mission", "a mission run (mission_file.c)"),
    FMB_SECTION("sensors", "sensors sampled at their own rates (sensors_file.c)"),
    FMB_SECTION("controller", "a sampled controller on the sensors (sensors_file.c)"),
    FMB_SECTION("environment", "the orbit (environment_file.c)"),
    FMB_FIELDS_END};

/* A sine signal: offset + amplitude sin(omega t + phase). */
typedef struct sine_in {
  double amplitude, period, frequency_hz, omega, phase, phase_deg, offset;
} sine_in;
static const fmbi_field sine_fields[] = {
    FMB_NUMBER(sine_in, "amplitude", amplitude, FMB_FIELD_REQUIRED, FMB_BOUND_LOAD, "(N or N m)",
               "the amplitude"),
    FMB_NUMBER(sine_in, "period", period, 0, 0, "s", "2 pi / omega"),
    FMB_NUMBER(sine_in, "frequency_hz", frequency_hz, 0,
               FMB_BOUND_OMEGA / (2 * 3.14159265358979323846), "Hz", "omega / (2 pi)"),
    FMB_NUMBER(sine_in, "omega", omega, 0, FMB_BOUND_OMEGA, "rad/s", "the angular frequency"),
    FMB_NUMBER(sine_in, "phase", phase, 0, FMB_BOUND_ANGLE, "rad", "the phase"),
    FMB_NUMBER(sine_in, "phase_deg", phase_deg, 0, FMB_BOUND_ANGLE * 180 / 3.14159265358979323846,
               "deg", "the phase in degrees"),
    FMB_NUMBER(sine_in, "offset", offset, 0, FMB_BOUND_LOAD, "(N or N m)", "added to the sine"),
    FMB_FIELDS_END};

/* A tabulated signal: a CSV file's column against its first (t). */
typedef struct table_in {
  char file[FMB_PATH_MAX], column[FMB_NAME_MAX];
} table_in;
static const fmbi_field table_fields[] = {
    FMB_STRING(table_in, "file", file, FMB_FIELD_REQUIRED, "the CSV file, relative to this file"),
    FMB_STRING(table_in, "column", column, 0, "the value column (default: the second)"),
    FMB_FIELDS_END};

/* The wrench on a body: force and torque, 3 signals each (inertial frame). */
static const fmbi_field wrench_fields[] = {FMB_SECTION("force", "3 signals (N)"),
                                           FMB_SECTION("torque", "3 signals (N m)"),
                                           FMB_FIELDS_END};

const fmbi_field *fmbi_scenario_fields(void) {
  return scenario_fields;
}

const fmbi_field *const *fmbi_scenario_tables(void) {
  static const fmbi_field *const tables[] = {scenario_fields, sine_fields, table_fields,
                                             wrench_fields, NULL};
  return tables;
}

static const double fmbi_pi = 3.14159265358979323846;

/* ---------------------------------------------------------------------------------------
 * Tabulated signals: CSV with a header row, first column t
 * ------------------------------------------------------------------------------------- */

/* A table being read: its file's error context, the chosen column and the samples so far.
 * Lines and fields have no fixed limit: the line buffer and the field list grow with the
 * file. */
typedef struct {
  const fmbi_yaml *y; /* the scenario: errors about the table as a whole name it */
  fmbi_yaml c;        /* errors inside the CSV name the CSV */
  const char *path, *column, *where;
  int yline, ncol, col, lineno;
  double *t, *v;
  int n, cap;
  char *buf; /* the current line */
  size_t len, bufcap;
  char **fields;
  int fieldcap;
} table_reader;

/* The next line of fp into r->buf (its break, LF, CR LF or CR, dropped; NUL-terminated, with
 * r->len bytes, NULs inside kept): 0 at the end of the file, -1 out of memory. */
static int table_next_line(table_reader *r, FILE *fp) {
  int ch;
  r->len = 0;
  while ((ch = getc(fp)) != EOF && ch != '\n' && ch != '\r') {
    if (r->len + 1 >= r->bufcap) {
      size_t nc = r->bufcap ? 2 * r->bufcap : 256;
      char *b = realloc(r->buf, nc);
      if (!b)
        return -1;
      r->buf = b, r->bufcap = nc;
    }
    r->buf[r->len++] = (char)ch;
  }
  if (ch == EOF && r->len == 0)
    return 0;
  if (ch == '\r' && (ch = getc(fp)) != '\n' && ch != EOF)
    ungetc(ch, fp);
  if (!r->buf && !(r->buf = malloc(r->bufcap = 256)))
    return -1;
  r->buf[r->len] = '\0';
  return 1;
}

/* Split line in place into trimmed fields (r->fields, grown as needed, NULL after the last);
 * the count, -1 out of memory. */
static int table_split(table_reader *r, char *line) {
  int n = 0;
  for (char *s = line;;) {
    char *end = strchr(s, ',');
    if (end)
      *end = '\0';
    if (n + 1 >= r->fieldcap) {
      int nc = r->fieldcap ? 2 * r->fieldcap : 16;
      char **f = realloc(r->fields, (size_t)nc * sizeof *f);
      if (!f)
        return -1;
      r->fields = f, r->fieldcap = nc;
    }
    r->fields[n++] = fmbi_csv_trim(s);
    r->fields[n] = NULL;
    if (!end)
      return n;
    s = end + 1;
  }
}

/* The header row: at least t and one value, and the value column (column, or the second) */
static fmb_status table_header(table_reader *r, char **fields, int nf) {
  r->ncol = nf;
  if (r->ncol < 2)
    return fmbi_yaml_fail(&r->c, FMB_ERR_INPUT, r->lineno, "",
                          "the header must name at least 2 columns (t and a value), found %d",
                          r->ncol);
  if (!r->column)
    r->col = 1;
  else
    for (int i = 1; i < r->ncol; i++)
      if (!strcmp(fields[i], r->column))
        r->col = i;
  if (r->col < 0) {
    const char *close = fmb_suggest_list(r->column, (const char *const *)fields + 1);
    return fmbi_yaml_fail(r->y, FMB_ERR_INPUT, r->yline, r->where,
                          "table file '%s' has no column '%s' (after the time column)%s%s%s",
                          r->path, r->column, close ? "; did you mean '" : "", close ? close : "",
                          close ? "'?" : "");
  }
  return FMB_OK;
}

/* A data row: t and the chosen value, finite and within their bounds, t strictly increasing;
 * appended */
static fmb_status table_row(table_reader *r, char **fields, int nf) {
  if (nf != r->ncol)
    return fmbi_yaml_fail(&r->c, FMB_ERR_INPUT, r->lineno, "", "expected %d values, found %d",
                          r->ncol, nf);
  double val[2];
  const char *txt[2] = {fields[0], fields[r->col]};
  for (int k = 0; k < 2; k++) {
    char *end, name[32];
    val[k] = strtod(txt[k], &end);
    if (end == txt[k] || *end || !isfinite(val[k]))
      return fmbi_yaml_fail(&r->c, FMB_ERR_INPUT, r->lineno, "",
                            "column %d must be a finite number, got '%s'", k ? r->col + 1 : 1,
                            txt[k]);
    snprintf(name, sizeof name, "column %d", k ? r->col + 1 : 1);
    fmb_status st = fmbi_yaml_bound(&r->c, r->lineno, "", name, val[k],
                                    k ? FMB_BOUND_LOAD : FMB_BOUND_TIME, k ? "(N or N m)" : "s");
    if (st)
      return st;
  }
  if (r->n > 0 && !(val[0] > r->t[r->n - 1]))
    return fmbi_yaml_fail(&r->c, FMB_ERR_INPUT, r->lineno, "",
                          "time must increase strictly: %.17g follows %.17g", val[0],
                          r->t[r->n - 1]);
  if (r->n == r->cap) {
    r->cap = r->cap ? 2 * r->cap : 64;
    double *nt = realloc(r->t, (size_t)r->cap * sizeof *r->t), *nv;
    if (nt)
      r->t = nt;
    nv = nt ? realloc(r->v, (size_t)r->cap * sizeof *r->v) : NULL;
    if (nv)
      r->v = nv;
    if (!nt || !nv)
      return fmbi_yaml_fail(&r->c, FMB_ERR_NOMEM, r->lineno, "", "out of memory");
  }
  r->t[r->n] = val[0];
  r->v[r->n] = val[1];
  r->n++;
  return FMB_OK;
}

/* The line in r->buf: refused if it holds a NUL byte, skipped if blank or a comment, else the
 * header or a data row */
static fmb_status table_line(table_reader *r) {
  if (memchr(r->buf, '\0', r->len))
    return fmbi_yaml_fail(&r->c, FMB_ERR_INPUT, r->lineno, "",
                          "a NUL byte at column %zu: a table is a text file (not binary, not "
                          "UTF-16)",
                          (size_t)((char *)memchr(r->buf, '\0', r->len) - r->buf) + 1);
  char *p = r->buf;
  while (isspace((unsigned char)*p))
    p++;
  if (!*p || *p == '#')
    return FMB_OK;
  int nf = table_split(r, p);
  if (nf < 0)
    return fmbi_yaml_fail(&r->c, FMB_ERR_NOMEM, r->lineno, "", "out of memory");
  return r->ncol == 0 ? table_header(r, r->fields, nf) : table_row(r, r->fields, nf);
}

/* A table signal: the CSV at path, column `column` (NULL: the first after t) against t */
static fmb_status read_table(const fmbi_yaml *y, const char *path, const char *column, int yline,
                             const char *where, fmb_signal **out) {
  table_reader r = {
      .y = y, .path = path, .column = column, .where = where, .yline = yline, .col = -1};
  r.c = (fmbi_yaml){path, y->err, NULL, NULL, NULL, NULL}; /* errors inside the CSV name the CSV */
  char what[1100];
  snprintf(what, sizeof what, "table file '%s'", path);
  FILE *fp = fmb_input_fopen(path, FMB_INPUT_MAX_TABLE, what, y->err);
  if (!fp)
    return fmbi_input_locate(y->err, y->file, yline, where);
  if (fmb_file_list_add(y->user, path, "an input table") != 0) { /* the scenario's inputs */
    fclose(fp);
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, yline, where, "out of memory");
  }
  fmb_status st = FMB_OK;
  int got;
  while (!st && (got = table_next_line(&r, fp)) != 0) {
    r.lineno++;
    st = got < 0 ? fmbi_yaml_fail(&r.c, FMB_ERR_NOMEM, r.lineno, "", "out of memory")
                 : table_line(&r);
  }
  if (!st && ferror(fp))
    st = fmbi_yaml_fail(&r.c, FMB_ERR_IO, r.lineno, "", "error reading the table: %s",
                        strerror(errno));
  if (!st && r.ncol == 0)
    st = fmbi_yaml_fail(&r.c, FMB_ERR_INPUT, 0, "", "empty table file (expected a header row)");
  if (!st && r.n == 0)
    st = fmbi_yaml_fail(&r.c, FMB_ERR_INPUT, r.lineno, "", "the table has no data rows");
  if (!st && !(*out = fmb_signal_table(r.t, r.v, r.n)))
    st = fmbi_yaml_fail(&r.c, FMB_ERR_NOMEM, 0, "", "out of memory");
  fclose(fp);
  free(r.buf);
  free(r.fields);
  free(r.t);
  free(r.v);
  return st;
}

/* ---------------------------------------------------------------------------------------
 * Signals: number | {sine: {...}} | {sum: [...]} | {table: {...}}
 * ------------------------------------------------------------------------------------- */

/* The angular frequency of a sine from exactly one of period, frequency_hz or omega, within
 * FMB_BOUND_OMEGA (omega t must stay finite, and so must what it drives). */
static fmb_status sine_omega(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                             sine_in *s, double *omega) {
  const double two_pi = 2.0 * fmbi_pi;
  int pl = line, has_p = fmbi_yaml_get(n, "period", &pl) != NULL;
  int has_f = fmbi_yaml_get(n, "frequency_hz", NULL) != NULL;
  if (has_p + has_f + (fmbi_yaml_get(n, "omega", NULL) != NULL) != 1)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                          "sine needs exactly one of period (s), frequency_hz or omega (rad/s)");
  *omega = has_f ? two_pi * s->frequency_hz : s->omega;
  if (has_p) {
    if (!(s->period > 0))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, pl, where, "period must be > 0, got %.17g",
                            s->period);
    if (!(s->period >= two_pi / FMB_BOUND_OMEGA) || s->period > FMB_BOUND_TIME)
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, pl, where,
                            "period = %.6g s is out of bounds: it must be in [%.6g, %g] s (2 pi / "
                            "period, the angular frequency, at most %g rad/s)",
                            s->period, two_pi / FMB_BOUND_OMEGA, FMB_BOUND_TIME, FMB_BOUND_OMEGA);
    *omega = two_pi / s->period;
  }
  return FMB_OK;
}

static fmb_status read_sine(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                            fmb_signal **out) {
  sine_in s = {0};
  double omega = 0;
  fmb_status st = fmbi_yaml_map(y, n, line, where, "sine");
  if (st)
    return st;
  line = fmbi_yaml_line(n, line);
  if ((st = fmbi_fields_read(y, n, line, where, sine_fields, &s)) ||
      (st = sine_omega(y, n, line, where, &s, &omega)))
    return st;
  if (fmbi_yaml_get(n, "phase", NULL) && fmbi_yaml_get(n, "phase_deg", NULL))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "give phase (rad) or phase_deg, not both");
  if (fmbi_yaml_get(n, "phase_deg", NULL))
    s.phase = s.phase_deg * fmbi_pi / 180.0;
  *out = fmb_signal_sine(s.amplitude, omega, s.phase, s.offset);
  return *out ? FMB_OK : fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, where, "out of memory");
}

static fmb_status read_signal(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                              fmb_signal **out);

static fmb_status read_sum(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                           fmb_signal **out) {
  int count;
  fmb_status st = fmbi_yaml_seq(y, n, line, where, "sum", &count);
  if (st)
    return st;
  line = fmbi_yaml_line(n, line);
  if (count < 1)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where, "sum needs at least one term");
  fmb_signal **terms = calloc((size_t)count, sizeof *terms);
  if (!terms)
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, where, "out of memory");
  void *it = NULL;
  struct fy_node *item;
  int i = 0;
  while (!st && (item = fy_node_sequence_iterate(n, &it)))
    st = read_signal(y, item, line, where, &terms[i++]);
  if (!st) {
    *out = fmb_signal_sum(terms, count); /* takes the terms, even on failure */
    if (!*out)
      st = fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, where, "out of memory");
  } else {
    for (int k = 0; k < count; k++)
      fmb_signal_free(terms[k]);
  }
  free(terms);
  return st;
}

static fmb_status read_table_signal(const fmbi_yaml *y, struct fy_node *n, int line,
                                    const char *where, fmb_signal **out) {
  table_in t = {"", ""};
  char path[FMB_PATH_MAX];
  int fline;
  fmb_status st = fmbi_yaml_map(y, n, line, where, "table");
  if (st || (st = fmbi_fields_read(y, n, fmbi_yaml_line(n, line), where, table_fields, &t)))
    return st;
  fmbi_yaml_get(n, "file", &fline);
  if (fmbi_path_join_dir(y->file, t.file, path, sizeof path))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, fline, where, "table file path is too long");
  return read_table(y, path, fmbi_yaml_get(n, "column", NULL) ? t.column : NULL, fline, where, out);
}

static fmb_status read_signal(const fmbi_yaml *y, struct fy_node *n, int line, const char *where,
                              fmb_signal **out) {
  *out = NULL;
  line = fmbi_yaml_line(n, line);
  if (n && fy_node_is_scalar(n)) {
    double v;
    fmb_status st =
        fmbi_yaml_number_bounded(y, n, line, where, "signal", FMB_BOUND_LOAD, "(N or N m)", &v);
    if (st)
      return st;
    *out = fmb_signal_const(v);
    return *out ? FMB_OK : fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, where, "out of memory");
  }
  if (!n || !fy_node_is_mapping(n) || fy_node_mapping_item_count(n) != 1)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                          "a signal is a number, {sine: {...}}, {sum: [...]} or "
                          "{table: {file: ..., column: ...}}");
  void *it = NULL;
  struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
  struct fy_node *k = fy_node_pair_key(p), *v = fy_node_pair_value(p);
  int vline = fmbi_yaml_line(v, line);
  size_t len = 0;
  const char *key = k && fy_node_is_scalar(k) ? fy_node_get_scalar(k, &len) : "";
  if (len == 4 && !memcmp(key, "sine", 4))
    return read_sine(y, v, vline, where, out);
  if (len == 3 && !memcmp(key, "sum", 3))
    return read_sum(y, v, vline, where, out);
  if (len == 5 && !memcmp(key, "table", 5))
    return read_table_signal(y, v, vline, where, out);
  return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, where,
                        "unknown signal kind '%.*s' (expected sine, sum or table, or a number)",
                        (int)(len > 40 ? 40 : len), key);
}

/* ---------------------------------------------------------------------------------------
 * Name resolution
 * ------------------------------------------------------------------------------------- */

/* "x1, y1, ..." for messages. */
static void coord_list(const fmb_model *m, char *buf, size_t bufsz) {
  size_t used = 0;
  buf[0] = '\0';
  for (int i = 0; i < fmb_model_ny(m) && used + 1 < bufsz; i++) {
    const char *name = fmb_model_coord_name(m, i);
    int k = snprintf(buf + used, bufsz - used, "%s%s", i ? ", " : "", name ? name : "?");
    if (k > 0)
      used += (size_t)k;
  }
}

int fmbi_scenario_initial_coord(const fmb_model *m, const char *key, char *name, size_t namesz,
                                int *rate, int *deg) {
  size_t len = strlen(key);
  *deg = len > 4 && !strcmp(key + len - 4, "_deg");
  snprintf(name, namesz, "%.*s", (int)(*deg ? len - 4 : len), key);
  int iy = fmb_model_find_coord(m, name);
  *rate = 0;
  if (iy < 0 && name[0] == 'd' && (iy = fmb_model_find_coord(m, name + 1)) >= 0)
    *rate = 1;
  return iy;
}

static const char *coord_next(int i, void *m) {
  return i < fmb_model_ny(m) ? fmb_model_coord_name(m, i) : NULL;
}

/* An unknown key of initial: (name without '_deg'): the closest coordinate or rate, as the
 * key would be written ("theta1_deg", "dtheta1"), into buf; 0 if none is close. */
static int initial_suggestion(const fmb_model *m, const char *name, int deg, char *buf,
                              size_t bufsz) {
  const char *c = fmb_suggest(name, coord_next, (void *)m);
  const char *r = name[0] == 'd' ? fmb_suggest(name + 1, coord_next, (void *)m) : NULL;
  int rate = r && (!c || fmbi_edit_distance(name + 1, r, 8) <= fmbi_edit_distance(name, c, 8));
  if (rate)
    c = r;
  if (c)
    snprintf(buf, bufsz, "%s%s%s", rate ? "d" : "", c, deg ? "_deg" : "");
  return c != NULL;
}

/* The bound of an initial value of coordinate iy (a rate when rate) in the key's unit. */
static double initial_bound(fmbi_coord_kind kind, int rate, int deg, const char **unit) {
  static const char *const units[3][2] = {
      {"m", "m/s"}, {"rad", "rad/s"}, {"(modal amplitude)", "(modal rate)"}};
  static const char *const deg_units[2] = {"deg", "deg/s"};
  double b = rate                       ? FMB_BOUND_RATE
             : kind == FMB_COORD_LENGTH ? FMB_BOUND_LENGTH
             : kind == FMB_COORD_ANGLE  ? FMB_BOUND_ANGLE
                                        : FMB_BOUND_RATE;
  *unit = deg ? deg_units[rate] : units[kind][rate];
  return deg ? b * 180.0 / fmbi_pi : b;
}

/* A quaternion component or an omega entry of initial: into slot 2 ny + k of buf. */
static fmb_status initial_direct(const fmbi_yaml *y, const fmb_model *m, struct fy_node *k,
                                 struct fy_node *v, int kline, const char *key, int direct,
                                 double *buf, char *set) {
  (void)k;
  double val;
  char where[FMB_NAME_MAX + 16];
  snprintf(where, sizeof where, "initial.%s", key);
  fmb_status st = fmbi_yaml_number(y, v, kline, where, "value", &val);
  if (st == FMB_OK)
    st = fmbi_yaml_bound(y, fmbi_yaml_line(v, kline), "initial", key, val, FMB_BOUND_RATE,
                         direct < fmb_model_nq(m) ? "(quaternion component)" : "rad/s");
  if (st != FMB_OK)
    return st;
  int slot = 2 * fmb_model_ny(m) + direct;
  if (set[slot])
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "initial", "%s is given twice",
                          fmb_model_state_name(m, direct));
  set[slot] = 1;
  buf[slot] = val;
  return FMB_OK;
}

/* One entry key: v of initial: into buf (fmbi_scenario_initial_size slots; set: the slots
 * given so far). */
static fmb_status initial_entry(const fmbi_yaml *y, const fmb_model *m, struct fy_node *k,
                                struct fy_node *v, int line, double *buf, char *set,
                                fmb_error **warnings, int *n_warnings) {
  int ny = fmb_model_ny(m), kline = fmbi_yaml_line(k, line);
  char key[FMB_NAME_MAX + 8], name[FMB_NAME_MAX + 8], where[FMB_NAME_MAX + 16], hint[80];
  fmb_status st = fmbi_yaml_string(y, k, kline, "initial", "key", key, sizeof key);
  if (st)
    return st;
  snprintf(where, sizeof where, "initial.%s", key);
  int rate, deg, iy = fmbi_scenario_initial_coord(m, key, name, sizeof name, &rate, &deg);
  int direct = iy < 0 ? fmbi_scenario_initial_direct(m, name) : -1;
  if (direct >= 0) /* a quaternion hinge's quat* or omega* entry: the state's own value */
    return initial_direct(y, m, k, v, kline, key, direct, buf, set);
  if (iy < 0 || iy >= ny) {
    char list[600];
    if (initial_suggestion(m, name, deg, hint, sizeof hint))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "initial",
                            "unknown coordinate or rate '%s': did you mean '%s'?", key, hint);
    coord_list(m, list, sizeof list);
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "initial",
                          "unknown coordinate or rate '%s' (coordinates: %s; a rate is 'd' + "
                          "coordinate; '_deg' means degrees)",
                          name, list);
  }
  fmbi_coord_kind kind = fmbi_scenario_coord_kind(m, iy);
  const char *cname = fmb_model_coord_name(m, iy), *unit;
  if (deg && kind != FMB_COORD_ANGLE)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "initial",
                          "'%s': '_deg' is for angles, and %s is %s", key, cname,
                          kind == FMB_COORD_LENGTH ? "a position (m)" : "a modal coordinate");
  double val, bound = initial_bound(kind, rate, deg, &unit);
  if ((st = fmbi_yaml_number(y, v, kline, where, "value", &val)) ||
      (st = fmbi_yaml_bound(y, fmbi_yaml_line(v, kline), "initial", key, val, bound, unit)))
    return st;
  int slot = rate * ny + iy;
  if (set[slot])
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "initial", "%s%s is given twice",
                          rate ? "d" : "", cname);
  set[slot] = 1;
  buf[slot] = deg ? val * fmbi_pi / 180.0 : val;
  if (kind == FMB_COORD_ANGLE && !rate && !deg && fabs(val) > 2.0 * fmbi_pi)
    fmbi_scenario_warn(warnings, n_warnings, y->file, kline, "initial",
                       "%s = %g rad is more than a full turn (2 pi): did you mean %s_deg: %g?", key,
                       val, key, val);
  return FMB_OK;
}

fmb_status fmbi_scenario_read_initial(const fmbi_yaml *y, const fmb_model *m, struct fy_node *root,
                                      double *state0, fmb_error **warnings, int *n_warnings) {
  int nb = fmbi_scenario_initial_size(m), line;
  struct fy_node *map = fmbi_yaml_get(root, "initial", &line);
  if (!map) { /* the zero configuration: a quaternion hinge at the identity */
    fmb_state_normalize_quats(m, state0);
    return FMB_OK;
  }
  fmb_status st = fmbi_yaml_map(y, map, line, "", "initial");
  if (st)
    return st;
  char *set = calloc((size_t)nb + 1, 1);
  double *buf = calloc((size_t)nb + 1, sizeof *buf);
  if (!set || !buf) {
    free(set), free(buf);
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, "initial", "out of memory");
  }
  void *it = NULL;
  struct fy_node_pair *p;
  while (!st && (p = fy_node_mapping_iterate(map, &it)))
    st = initial_entry(y, m, fy_node_pair_key(p), fy_node_pair_value(p), line, buf, set, warnings,
                       n_warnings);
  char msg[256];
  if (!st && fmbi_scenario_initial_finish(m, buf, set, state0, msg, sizeof msg) != FMB_OK)
    st = fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "initial", "%s", msg);
  free(set);
  free(buf);
  return st;
}

static fmb_status read_wrench(const fmbi_yaml *y, struct fy_node *v, int line, const char *where,
                              fmb_scenario *sc, int body) {
  fmb_status st;
  if ((st = fmbi_yaml_map(y, v, line, where, "a body input")))
    return st;
  line = fmbi_yaml_line(v, line);
  if ((st = fmbi_fields_check_keys(y, v, line, where, wrench_fields)))
    return st;
  for (int part = 0; part < 2; part++) {
    int vline, count;
    struct fy_node *seq = fmbi_yaml_get(v, wrench_fields[part].key, &vline);
    if (!seq)
      continue;
    if ((st = fmbi_yaml_seq(y, seq, vline, where, wrench_fields[part].key, &count)))
      return st;
    if (count != 3)
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, vline, where,
                            "%s must have 3 signals (x, y, z, inertial frame), found %d",
                            wrench_fields[part].key, count);
    for (int i = 0; i < 3; i++) {
      fmb_signal **slot = &sc->wrench_input[6 * body + 3 * part + i];
      if ((st = read_signal(y, fmbi_yaml_item(seq, i), vline, where, slot)))
        return st;
    }
  }
  return FMB_OK;
}

/* The names an input may take: hinges, bodies, then the revolute and prismatic coordinates. */
static const char *input_name_next(int i, void *user) {
  const fmb_model *m = user;
  int n = fmb_model_nhinge(m);
  if (i < n)
    return fmb_model_hinge_name(m, i);
  if (i < 2 * n)
    return fmb_model_body_name(m, i - n);
  i -= 2 * n;
  return i < n ? (fmb_model_hinge_type(m, i) == FMB_HINGE_REVOLUTE ||
                          fmb_model_hinge_type(m, i) == FMB_HINGE_PRISMATIC
                      ? fmb_model_coord_name(m, fmb_model_hinge_yoff(m, i))
                      : fmb_model_hinge_name(m, i))
               : NULL;
}

static fmb_status read_inputs(const fmbi_yaml *y, struct fy_node *map, int line, fmb_scenario *sc) {
  const fmb_model *m = sc->model;
  fmb_status st = fmbi_yaml_map(y, map, line, "", "inputs");
  void *it = NULL;
  struct fy_node_pair *p;
  while (!st && (p = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(p), *v = fy_node_pair_value(p);
    int kline = fmbi_yaml_line(k, line), vline = fmbi_yaml_line(v, kline);
    char key[FMB_NAME_MAX], where[FMB_NAME_MAX + 16];
    if ((st = fmbi_yaml_string(y, k, kline, "inputs", "key", key, sizeof key)))
      break;
    snprintf(where, sizeof where, "inputs.%s", key);
    int b = fmb_model_find_body(m, key);
    if (b >= 0) {
      st = read_wrench(y, v, vline, where, sc, b);
      continue;
    }
    int j = fmb_model_find_hinge(m, key);
    if (j < 0) {
      const char *close = fmb_suggest(key, input_name_next, (void *)m);
      st = fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "inputs",
                          "'%s' is not a hinge, hinge coordinate or body of model %s%s%s%s", key,
                          fmb_model_name(m), close ? ": did you mean '" : "", close ? close : "",
                          close ? "'?" : "");
      break;
    }
    const char *hname = fmb_model_hinge_name(m, j);
    fmb_hinge_type type = fmb_model_hinge_type(m, j);
    if (type != FMB_HINGE_REVOLUTE && type != FMB_HINGE_PRISMATIC) {
      st = fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "inputs",
                          "hinge %s is %s: only revolute hinges (a torque, N m) and prismatic "
                          "hinges (a force, N) take a hinge input%s",
                          hname, type == FMB_HINGE_FREE ? "a free hinge" : "fixed",
                          type == FMB_HINGE_FREE
                              ? "; put forces on its child body as {force: [...], torque: [...]}"
                              : "");
      break;
    }
    int iy = fmb_model_hinge_yoff(m, j);
    if (sc->hinge_input[iy]) {
      st = fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "inputs",
                          "the input of hinge %s is given twice (by hinge or coordinate name)",
                          hname);
      break;
    }
    st = read_signal(y, v, vline, where, &sc->hinge_input[iy]);
  }
  return st;
}

/* ---------------------------------------------------------------------------------------
 * The scenario
 * ------------------------------------------------------------------------------------- */

fmb_status fmbi_scenario_model_path(const fmbi_yaml *y, struct fy_node *root, char *path,
                                    size_t pathsz, int *line) {
  struct fy_node *n;
  char rel[FMB_PATH_MAX];
  fmb_status st = fmbi_yaml_require(y, root, 1, "", "model", &n, line);
  if (!st)
    st = fmbi_yaml_string(y, n, *line, "", "model", rel, sizeof rel);
  if (st)
    return st;
  if (fmbi_path_join_dir(y->file, rel, path, pathsz))
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, *line, "", "model path is too long");
  char what[1100];
  snprintf(what, sizeof what, "model file '%s'", path);
  if (fmbi_input_check(path, FMB_YAML_MAX_BYTES, what, y->err))
    return fmbi_input_locate(y->err, y->file, *line, "");
  return FMB_OK;
}

static fmb_status read_model_ref(const fmbi_yaml *y, struct fy_node *root, fmb_scenario *sc) {
  int line;
  fmb_status st = fmbi_scenario_model_path(y, root, sc->model_file, sizeof sc->model_file, &line);
  if (st)
    return st;
  fmb_error *w = NULL;
  int nw = 0;
  sc->model = fmbi_model_load_inputs(sc->model_file, y->load, y->err, &w, &nw, sc->inputs);
  for (int i = 0; i < nw; i++) /* the model reader's warnings are the scenario's too */
    fmbi_scenario_warn(&sc->warnings, &sc->n_warnings, w[i].file, w[i].line, w[i].where, "%s",
                       w[i].msg);
  free(w);
  if (!sc->model) {
    fmb_error_append(y->err, " (model of scenario %s:%d)", y->file, line);
    return y->err->status;
  }
  return FMB_OK;
}

/* The run settings of scenario_fields, then what joins them: dt <= t_final, the integrator
 * and the computational path (solver: gauss | cholesky | tree; assembly: composite |
 * jourdain | articulated; a solver alone selects composite: a path that solves Z). */
static fmb_status read_settings(const fmbi_yaml *y, struct fy_node *root, fmb_scenario *sc) {
  sc->output_every = 1;
  sc->method = FMB_METHOD_GILL;
  sc->rtol = 1e-8; /* tolerances of the adaptive (SUNDIALS) integrators; gill and rk4 ignore */
  sc->atol = 1e-10;
  fmb_options_default(&sc->options);
  int line;
  fmb_status st;
  if ((st = fmbi_fields_read_values(y, root, 1, "", scenario_fields, sc)))
    return st;
  if (fmbi_yaml_get(root, "dt", &line) && sc->dt > sc->t_final)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "", "dt (%.17g) must not exceed t_final (%.17g)",
                          sc->dt, sc->t_final);
  struct fy_node *n = fmbi_yaml_get(root, "integrator", &line);
  if (n) {
    char buf[32];
    if (fmbi_yaml_string(y, n, line, "", "integrator", buf, sizeof buf) ||
        !fmb_method_from_name(buf, &sc->method))
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "", "integrator must be %s", FMB_METHOD_NAMES);
  }
  int k;
  if ((st = fmbi_fields_choice(y, root, 1, "", scenario_fields, "solver", &k, NULL)))
    return st;
  if (k >= 0) { /* without an assembly: a path that solves Z (the articulated default forms none) */
    sc->options.solver = (fmb_solver_kind)k;
    sc->options.assembly = FMB_ASSEMBLY_COMPOSITE;
  }
  if ((st = fmbi_fields_choice(y, root, 1, "", scenario_fields, "assembly", &k, NULL)))
    return st;
  if (k >= 0)
    sc->options.assembly = (fmb_assembly_kind)k;
  return FMB_OK;
}

/* The output columns, a list of distinct names (absent: all) */
static fmb_status read_columns(const fmbi_yaml *y, struct fy_node *root, fmb_scenario *sc) {
  fmb_status st;
  int line, count;
  struct fy_node *n = fmbi_yaml_get(root, "columns", &line);
  if (!n)
    return FMB_OK;
  if ((st = fmbi_yaml_seq(y, n, line, "", "columns", &count)))
    return st;
  line = fmbi_yaml_line(n, line);
  if (count < 1)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "",
                          "columns must name at least one column (leave it out for all)");
  sc->columns = calloc((size_t)count, sizeof *sc->columns);
  sc->column_lines = calloc((size_t)count, sizeof *sc->column_lines);
  if (!sc->columns || !sc->column_lines)
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, "", "out of memory");
  for (int i = 0; i < count; i++) {
    char f[24];
    snprintf(f, sizeof f, "columns[%d]", i);
    struct fy_node *item = fmbi_yaml_item(n, i);
    int iline = fmbi_yaml_line(item, line);
    if ((st = fmbi_yaml_string(y, item, iline, "", f, sc->columns[i], FMB_NAME_MAX)))
      return st;
    sc->column_lines[i] = iline;
    for (int j = 0; j < i; j++)
      if (!strcmp(sc->columns[i], sc->columns[j]))
        return fmbi_yaml_fail(y, FMB_ERR_INPUT, iline, "", "column %s is listed twice",
                              sc->columns[i]);
    sc->n_columns = i + 1;
  }
  return FMB_OK;
}

/* The scenario's sections in order: header, model, run settings, columns, initial, inputs */
static fmb_status read_scenario(const fmbi_yaml *y, struct fy_node *root, void *obj) {
  fmb_scenario *sc = obj;
  fmb_status st;
  struct fy_node *n;
  int line;
  snprintf(sc->file, sizeof sc->file, "%s", y->file);
  if ((st = fmbi_fields_check_keys(y, root, 1, "", scenario_fields)))
    return st;
  if ((st = fmbi_yaml_header(y, root, "flexmb-scenario")))
    return st;
  if (!(sc->inputs = fmb_file_list_new()) ||
      fmb_file_list_add(sc->inputs, y->file, "the scenario") != 0)
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, 0, "", "out of memory");
  fmbi_yaml yi = *y; /* the input tables are recorded in sc->inputs */
  yi.user = sc->inputs;
  if ((st = read_model_ref(y, root, sc)))
    return st;
  const fmb_model *m = sc->model;
  int ny = fmb_model_ny(m), nb = fmb_model_nbody(m), nstate = fmb_model_nstate(m);
  if ((st = read_settings(y, root, sc)) || (st = read_columns(y, root, sc)))
    return st;
  if ((n = fmbi_yaml_get(root, "environment", &line)) &&
      (st = fmbi_environment_read(y, n, line, &sc->options)))
    return st;
  sc->state0 = calloc((size_t)(nstate > 0 ? nstate : 1), sizeof *sc->state0);
  sc->hinge_input = calloc((size_t)(ny > 0 ? ny : 1), sizeof *sc->hinge_input);
  sc->wrench_input = calloc((size_t)(nb > 0 ? 6 * nb : 1), sizeof *sc->wrench_input);
  if (!sc->state0 || !sc->hinge_input || !sc->wrench_input)
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, 0, "", "out of memory");
  if ((st = fmbi_scenario_read_initial(y, m, root, sc->state0, &sc->warnings, &sc->n_warnings)))
    return st;
  if ((n = fmbi_yaml_get(root, "mission", &line)))
    sc->mission_line = line;
  if ((n = fmbi_yaml_get(root, "inputs", &line)) && sc->mission_line > 0)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "inputs",
                          "a mission scenario (mission: at line %d) takes no inputs: its joint "
                          "control computes every torque, and inputs would be ignored (remove "
                          "inputs:, or mission: for a plain run)",
                          sc->mission_line);
  if (n && (st = read_inputs(&yi, n, line, sc)))
    return st;
  if ((n = fmbi_yaml_get(root, "prescribed", &line)) && sc->mission_line > 0)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "prescribed",
                          "a mission scenario prescribes through its mission: section");
  if (n && (st = fmbi_scenario_read_prescribed(y, n, line, sc)))
    return st;
  if ((st = fmbi_scenario_read_actuators(y, root, sc))) /* actuators_file.c */
    return st;
  return fmbi_sensors_read(y, root, m, &sc->gnc);
}

static void scenario_destroy(void *sc) {
  fmb_scenario_free(sc);
}

fmb_scenario *fmb_scenario_load(const char *path, fmb_error *err) {
  return fmb_scenario_load_opts(path, NULL, err);
}

fmb_scenario *fmb_scenario_load_opts(const char *path, const fmb_load_options *opt,
                                     fmb_error *err) {
  fmb_scenario *sc = fmbi_yaml_load_opts(path, opt, err, "scenario file", sizeof(fmb_scenario),
                                         read_scenario, scenario_destroy);
  if (sc && fmbi_load_options_keep(&sc->load, opt) != 0) { /* for its mission and summary */
    fmb_scenario_free(sc);
    fmb_errorf(err, FMB_ERR_NOMEM, path, 0, "", "out of memory");
    return NULL;
  }
  return sc;
}
