/* Tests of src/io/scenario_file.c: every field, name mapping onto the compiled model, the input
 * callback, the verification scenarios V1 and V2 of conventions §7, and errors with file and line.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "flexmb/run.h"
#include "run/run_options.h"
#include "testerror.h"
#include "testutil.h"

#define DATA(name) FLEXMB_TEST_DATA "/" name
#define SCEN(name) FLEXMB_SOURCE_DIR "/models/scenarios/" name

static const double pi = 3.14159265358979323846;

static int coord(const fmb_scenario *sc, const char *name) {
  int iy = fmb_model_find_coord(sc->model, name);
  CHECK(iy >= 0);
  return iy < 0 ? 0 : iy;
}

static void test_ok(void) {
  fmb_error e;
  fmb_scenario *sc = fmb_scenario_load(DATA("scen_ok.yaml"), &e);
  CHECK(sc != NULL);
  if (!sc)
    return;
  const fmb_model *m = sc->model;
  int ny = fmb_model_ny(m), nb = fmb_model_nbody(m);
  CHECK(strstr(sc->file, "scen_ok.yaml") && strstr(sc->model_file, "data/model_ok.yaml"));
  CHECK(sc->t_final == 2.5 && sc->dt == 0.005 && sc->output_every == 4);
  CHECK(sc->method == FMB_METHOD_RK4 && sc->options.solver == FMB_SOLVER_CHOLESKY);
  /* a solver without an assembly asks for a path that solves Z */
  CHECK(sc->options.assembly == FMB_ASSEMBLY_COMPOSITE);
  CHECK(sc->options.refine_eps == 1e-10 && sc->options.refine_max_iter == 7);
  fmb_options def;
  fmb_options_default(&def);
  CHECK(sc->options.euler_cos_min == def.euler_cos_min);
  CHECK(sc->n_columns == 3 && !strcmp(sc->columns[0], "t") && !strcmp(sc->columns[2], "dtheta1"));
  /* initial state: [y; ydot; work accumulators] */
  CHECK_NEAR(sc->state0[coord(sc, "theta1")], 60 * pi / 180, 1e-15);
  CHECK(sc->state0[ny + coord(sc, "theta1")] == 0.25);
  CHECK(sc->state0[coord(sc, "z1")] == 1.5);
  CHECK_NEAR(sc->state0[ny + coord(sc, "q4")], 10 * pi / 180, 1e-15);
  CHECK(sc->state0[coord(sc, "q4")] == 0 && sc->state0[2 * ny] == 0 && sc->state0[2 * ny + 1] == 0);
  CHECK(fmb_model_nstate(m) == 2 * ny + 2);

  /* inputs: added into what the caller passes */
  double *tau = calloc((size_t)ny, sizeof *tau), *w = calloc((size_t)(6 * nb), sizeof *w);
  int b1 = fmb_model_find_body(m, "B1");
  CHECK(b1 >= 0);
  double times[4] = {0.0, 1.0, 2.0, 4.0}, table[4] = {0.0, 10.0, 20.0, 30.0};
  for (int k = 0; k < 4; k++) {
    double t = times[k];
    for (int i = 0; i < ny; i++)
      tau[i] = 1.0;
    memset(w, 0, (size_t)(6 * nb) * sizeof *w);
    CHECK(fmb_scenario_inputs(t, sc->state0, tau, w, sc) == 0);
    CHECK_NEAR(tau[coord(sc, "theta1")], 1.0 + 10 * sin(2 * pi * t / 5), 1e-13);
    CHECK(tau[coord(sc, "q3")] == 1.0 + 2.0);
    CHECK_NEAR(tau[coord(sc, "q4")], 1.0 - 3.0 + 0.5 + sin(pi * t + pi / 2), 1e-13);
    CHECK(tau[coord(sc, "x1")] == 1.0); /* no input */
    CHECK(w[6 * b1 + 0] == 1.0 && w[6 * b1 + 1] == 0.0);
    CHECK_NEAR(w[6 * b1 + 2], table[k], 1e-13);
    CHECK_NEAR(w[6 * b1 + 4], 2 * sin(3 * t), 1e-13);
    CHECK(w[6 * b1 + 3] == 0.0 && w[6 * b1 + 5] == 0.0);
  }
  free(tau);
  free(w);
  fmb_scenario_free(sc);
}

/* Spec §7: Table 4 torques, Theta0, tf 20, Gill 0.01, every step. */
static void check_verification(const char *path, int n_wings, int ny_expected) {
  fmb_error e;
  fmb_scenario *sc = fmb_scenario_load(path, &e);
  CHECK(sc != NULL);
  if (!sc) {
    char buf[2048];
    fprintf(stderr, "  %s\n", fmb_error_format(&e, buf, sizeof buf));
    return;
  }
  int ny = fmb_model_ny(sc->model);
  CHECK(ny == ny_expected);
  CHECK(sc->t_final == 20 && sc->dt == 0.01 && sc->output_every == 1);
  CHECK(sc->method == FMB_METHOD_GILL && sc->options.solver == FMB_SOLVER_GAUSS);
  CHECK(sc->options.assembly == FMB_ASSEMBLY_ARTICULATED); /* the default path */
  CHECK(sc->n_columns == 0);
  const double theta0[7] = {60, 90, 0, -60, 0, -30, 110};
  for (int i = 0; i < 7; i++) {
    char name[16];
    snprintf(name, sizeof name, "theta%d", i + 1);
    CHECK_NEAR(sc->state0[coord(sc, name)], theta0[i] * pi / 180, 1e-15);
  }
  for (int i = 0; i < ny; i++) {
    const char *name = fmb_model_coord_name(sc->model, i);
    if (strncmp(name, "theta", 5))
      CHECK(sc->state0[i] == 0.0);
    CHECK(sc->state0[ny + i] == 0.0);
  }
  double *tau = calloc((size_t)ny, sizeof *tau);
  double *w = calloc((size_t)(6 * fmb_model_nbody(sc->model)), sizeof *w);
  for (double t = 0.0; t <= 20.0; t += 0.73) {
    for (int i = 0; i < ny; i++)
      tau[i] = 0.0;
    fmb_scenario_inputs(t, sc->state0, tau, w, sc);
    const double want[7] = {10 * sin(2 * pi * t / 5),      2, -3, 5 * sin(pi * t),
                            10 * sin(pi * t / 2 + pi / 4), 3, 5};
    for (int i = 0; i < 7; i++) {
      char name[16];
      snprintf(name, sizeof name, "theta%d", i + 1);
      CHECK_NEAR(tau[coord(sc, name)], want[i], 1e-12);
    }
    const char *wings[4] = {"q2", "q3", "q11", "q12"};
    for (int i = 0; i < n_wings; i++)
      CHECK(tau[coord(sc, wings[i])] == 0.0);
    for (int i = 0; i < 6; i++)
      CHECK(tau[i] == 0.0); /* free base: no generalized force */
  }
  for (int i = 0; i < 6 * fmb_model_nbody(sc->model); i++)
    CHECK(w[i] == 0.0);
  free(tau);
  free(w);
  fmb_scenario_free(sc);
}

static void test_errors(void) {
  fmb_error e;
  CHECK(fmb_scenario_load(DATA("no_such_scenario.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_IO, "no_such_scenario.yaml", 0, "cannot open");
  CHECK(fmb_scenario_load(DATA("scen_bad_dt.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_bad_dt.yaml", 6, "dt must be > 0, got 0");
  CHECK(fmb_scenario_load(DATA("scen_missing_tfinal.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_missing_tfinal.yaml", 1, "missing required field 't_final'");
  CHECK(fmb_scenario_load(DATA("scen_unknown_field.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_unknown_field.yaml", 5, "unknown field 't_end'");
  CHECK(fmb_scenario_load(DATA("scen_output_every.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_output_every.yaml", 11, "output_every must be >= 1");
  CHECK(fmb_scenario_load(DATA("scen_unknown_coord.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_unknown_coord.yaml", 17,
              "unknown coordinate or rate 'theta9_deg': did you mean 'theta1_deg'?");
  CHECK(fmb_scenario_load(DATA("scen_unknown_input.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_unknown_input.yaml", 20, "'H99' is not a hinge");
  CHECK(fmb_scenario_load(DATA("scen_free_input.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_free_input.yaml", 20, "free hinge");
  CHECK(fmb_scenario_load(DATA("scen_twice.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_twice.yaml", 20, "given twice");
  CHECK(fmb_scenario_load(DATA("scen_bad_signal.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_bad_signal.yaml", 19, "period");
  CHECK(strcmp(e.where, "inputs.H2") == 0);
  CHECK(fmb_scenario_load(DATA("scen_nan.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_nan.yaml", 16, "finite");
  /* errors inside a CSV table name the CSV */
  CHECK(fmb_scenario_load(DATA("scen_bad_table.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "tau_bad.csv", 4, "increase");
  /* a missing model is reported where the scenario names it */
  CHECK(fmb_scenario_load(DATA("scen_missing_model.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_IO, "scen_missing_model.yaml", 4, "no_such_model.yaml");
}

#define BAD(name) FLEXMB_TEST_DATA "/bad/" name

/* A scenario with the model of model_ok.yaml and the given lines after the time grid,
 * written to scen_hard.yaml beside a copy of tau.csv's directory (tests/data). */
static fmb_scenario *load_text(const char *extra, fmb_error *e) {
  FILE *fp = fopen("scen_hard.yaml", "w");
  CHECK(fp != NULL);
  if (!fp)
    return NULL;
  fprintf(fp, "format: flexmb-scenario\nversion: 1\nmodel: %s\nt_final: 1\ndt: 0.1\n%s",
          DATA("model_ok.yaml"), extra);
  fclose(fp);
  return fmb_scenario_load("scen_hard.yaml", e);
}

/* A table of the given bytes (n of them) as the force of B1, x; the scenario's load. */
static fmb_scenario *load_table(const char *bytes, size_t n, fmb_error *e) {
  FILE *fp = fopen("hard_table.csv", "wb");
  CHECK(fp != NULL);
  if (!fp)
    return NULL;
  fwrite(bytes, 1, n, fp);
  fclose(fp);
  return load_text("inputs:\n  B1: {force: [{table: {file: hard_table.csv}}, 0, 0]}\n", e);
}

/* Bounds, warnings, the mission's inputs, the lines of the columns, and tables without fixed
 * limits that refuse NUL bytes. */
static void test_hardened(void) {
  fmb_error e;
  fmb_scenario *sc;
  /* values whose products overflow later, each refused at its line with its bound */
  static const struct {
    const char *text, *words;
    int line;
  } bad[] = {
      {"initial:\n  theta1_deg: 1e308\n", "|theta1_deg| <= 5.72958e+07 deg", 7},
      {"initial:\n  dz1: 1e160\n", "|dz1| <= 1e+06 m/s", 7},
      {"initial:\n  z1: -1e300\n", "|z1| <= 1e+09 m", 7},
      {"initial:\n  z1_deg: 1\n", "'_deg' is for angles, and z1 is a position", 7},
      {"inputs:\n  H2: {sine: {amplitude: 1,\n    frequency_hz: 1e308}}\n", "|frequency_hz|", 8},
      {"inputs:\n  H2: {sine: {amplitude: 1,\n    period: 1e-320}}\n", "period = ", 8},
      {"inputs:\n  H2: {sine: {amplitude: 1, omega: 1e10}}\n", "|omega| <= 1e+09", 7},
      {"inputs:\n  H2: {sine: {amplitude: 1e300, omega: 1}}\n", "|amplitude| <= 1e+12", 7},
      {"inputs:\n  H2: 1e13\n", "|signal| <= 1e+12", 7},
      {"refine_max_iterations: 1000000000\n", "must be in [1, 1000]", 6},
      {"initial:\n  thetaa1: 1\n", "did you mean 'theta1'?", 7},
      {"initial:\n  dthetaa1_deg: 1\n", "did you mean 'dtheta1_deg'?", 7},
      {"inputs:\n  H22: 1\n", "did you mean 'H2'?", 7},
      {"mission:\n  plan: {type: joint}\ninputs:\n  H2: 1\n", "takes no inputs", 8}};
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    CHECK(load_text(bad[k].text, &e) == NULL);
    check_error(&e, FMB_ERR_INPUT, "scen_hard.yaml", bad[k].line, bad[k].words);
  }
  /* an angle above 2 pi in radians: accepted, with a warning that names the _deg key */
  sc = load_text("initial:\n  theta1: 60\n  dtheta1: 60\n  z1: 60\n", &e);
  CHECK(sc && sc->n_warnings == 1);
  if (sc && sc->n_warnings == 1) {
    const fmb_error *w = &sc->warnings[0];
    CHECK(w->status == FMB_OK && w->line == 7 && strstr(w->file, "scen_hard.yaml"));
    CHECK(strstr(w->msg, "did you mean theta1_deg: 60?") != NULL);
    CHECK(sc->state0[coord(sc, "theta1")] == 60.0);
  }
  fmb_scenario_free(sc);
  sc = load_text("initial:\n  theta1: 6\n", &e);
  CHECK(sc && sc->n_warnings == 0);
  fmb_scenario_free(sc);
  /* the line of every column name */
  sc = load_text("columns:\n  - t\n  - theta1\n", &e);
  CHECK(sc && sc->n_columns == 2 && sc->column_lines && sc->column_lines[0] == 7 &&
        sc->column_lines[1] == 8);
  fmb_scenario_free(sc);
  /* tables: a NUL byte is refused at its line, CR and CR LF end lines, no limit on the line
   * length or the number of columns */
  static const char nul[] = "t,f\n0,1\n1,\0002\n2,3\n";
  CHECK(load_table(nul, sizeof nul - 1, &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "hard_table.csv", 3, "a NUL byte at column 3");
  static const char cr[] = "t,f\r0,1\r1,2\r\n2,4\n";
  sc = load_table(cr, sizeof cr - 1, &e);
  CHECK(sc != NULL);
  if (sc) {
    int b1 = fmb_model_find_body(sc->model, "B1");
    double tau[64] = {0}, w[64] = {0};
    fmb_scenario_inputs(1.5, sc->state0, tau, w, sc);
    CHECK(b1 >= 0 && w[6 * b1] == 3.0);
  }
  fmb_scenario_free(sc);
  size_t cols = 3000, cap = 64 * cols;
  char *wide = malloc(cap);
  CHECK(wide != NULL);
  if (wide) {
    size_t n = 0;
    for (int row = -1; row < 2; row++) {
      for (size_t c = 0; c < cols; c++)
        n += (size_t)snprintf(wide + n, cap - n, c ? ",%s%zu" : "%s%zu",
                              row < 0 ? (c ? "col" : "t") : "",
                              row < 0 ? c : (size_t)row * (c ? c : 1));
      wide[n++] = '\n';
    }
    sc = load_table(wide, n, &e);
    CHECK(sc != NULL);
    if (!sc)
      fprintf(stderr, "  %s\n", e.msg);
    if (sc) {
      int b1 = fmb_model_find_body(sc->model, "B1");
      double tau[64] = {0}, w[64] = {0};
      fmb_scenario_inputs(0.5, sc->state0, tau, w, sc);
      CHECK(b1 >= 0 && w[6 * b1] == 0.5); /* column 1: 0 at t = 0, 1 at t = 1 */
    }
    fmb_scenario_free(sc);
    free(wide);
  }
  remove("hard_table.csv");
  remove("scen_hard.yaml");
}

/* The run options' path: a solver alone selects the composite assembly (the articulated
 * default forms no Z); an assembly given with it is kept. */
static void test_run_path(void) {
  fmb_options base;
  fmb_options_default(&base);
  CHECK(base.assembly == FMB_ASSEMBLY_ARTICULATED);
  fmb_run_options ro;
  fmb_run_options_default(&ro);
  fmb_options o = fmbi_run_path(&base, &ro);
  CHECK(o.assembly == FMB_ASSEMBLY_ARTICULATED);
  ro.solver_set = 1, ro.solver = FMB_SOLVER_GAUSS;
  o = fmbi_run_path(&base, &ro);
  CHECK(o.assembly == FMB_ASSEMBLY_COMPOSITE && o.solver == FMB_SOLVER_GAUSS);
  ro.assembly_set = 1, ro.assembly = FMB_ASSEMBLY_JOURDAIN;
  o = fmbi_run_path(&base, &ro);
  CHECK(o.assembly == FMB_ASSEMBLY_JOURDAIN && o.solver == FMB_SOLVER_GAUSS);
  ro.solver_set = 0, ro.assembly = FMB_ASSEMBLY_ARTICULATED;
  o = fmbi_run_path(&base, &ro);
  CHECK(o.assembly == FMB_ASSEMBLY_ARTICULATED);
}

/* A prismatic coordinate in a scenario: its initial value and rate in metres (no _deg form:
 * s1_deg is refused at its line), a force input on the prismatic hinge (the generalized
 * force of s1, N), and a run that moves the 2 kg slider as Newton says: under a constant
 * force F, s1(T) = s0 + v0 T + F T^2 / (2 m), which RK4 integrates exactly (a quadratic). */
static void test_prismatic(void) {
  fmb_error e;
  fmb_scenario *sc = fmb_scenario_load(DATA("scen_prismatic.yaml"), &e);
  CHECK(sc != NULL);
  if (!sc)
    return;
  const fmb_model *m = sc->model;
  int iy = coord(sc, "s1"), nq = fmb_model_nq(m);
  CHECK(fmb_model_hinge_type(m, 0) == FMB_HINGE_PRISMATIC && fmb_model_ny(m) == 1);
  CHECK(sc->state0[fmb_model_coord_qidx(m, iy)] == 0.3 && sc->state0[nq + iy] == -0.1);
  double tau = 0, wrench[6] = {0};
  fmb_scenario_inputs(0.5, sc->state0, &tau, wrench, sc);
  CHECK(tau == 4);
  fmb_run_options ro;
  fmb_run_options_default(&ro);
  fmb_run_report rep;
  CHECK(fmb_run_scenario(sc, &ro, "prismatic.csv", &rep, &e) == FMB_OK);
  FILE *fp = fopen("prismatic.csv", "r");
  CHECK(fp != NULL);
  char line[4096], last[4096] = "", head[4096] = "";
  while (fp && fgets(line, sizeof line, fp))
    if (!head[0])
      snprintf(head, sizeof head, "%s", line);
    else
      snprintf(last, sizeof last, "%s", line);
  if (fp)
    fclose(fp);
  int col = -1, k = 0; /* the columns t and s1 */
  for (char *tok = strtok(head, ",\n"); tok; tok = strtok(NULL, ",\n"), k++)
    if (!strcmp(tok, "s1"))
      col = k;
  CHECK(col > 0);
  double t = strtod(last, NULL), s1 = NAN;
  k = 0;
  for (char *tok = strtok(last, ",\n"); tok; tok = strtok(NULL, ",\n"), k++)
    if (k == col)
      s1 = strtod(tok, NULL);
  double want = 0.3 - 0.1 * t + 4.0 * t * t / (2.0 * 2.0);
  printf("prismatic slider: s1(%g) = %.17g, Newton %.17g\n", t, s1, want);
  CHECK(t == 1);
  CHECK_NEAR(s1, want, 1e-12);
  remove("prismatic.csv");
  fmb_scenario_free(sc);
  CHECK(fmb_scenario_load(DATA("scen_prismatic_deg.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "scen_prismatic_deg.yaml", 9,
              "'s1_deg': '_deg' is for angles, and s1 is a position (m)");
}

int main(void) {
  RUN_CASE(test_run_path());
  RUN_CASE(test_ok());
  RUN_CASE(check_verification(SCEN("V1.yaml"), 2, 15));
  RUN_CASE(check_verification(SCEN("V2.yaml"), 4, 17));
  RUN_CASE(test_errors());
  RUN_CASE(test_hardened());
  RUN_CASE(test_prismatic());
  TEST_MAIN_END();
}
