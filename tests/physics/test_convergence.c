/* Convergence studies (docs/verification.md): Gill's order on V3; the tip deflection of B2
 * and B11 against the number of modes per wing, 1..5; the step at which Gill goes unstable
 * for the highest mode, and the guard (fmb_options.max_omega_dt, src/run/simulate.c) that
 * refuses such a step with a clear message and exit code 2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/compare.h"
#include "flexmb/run.h"
#include "testshell.h"
#include "testutil.h"

static char out[8192];

static int sh(const char *cmd) {
  return tu_sh(cmd, "convergence_out.txt", out, sizeof out);
}

static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return NULL;
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, fp);
  buf[n] = '\0';
  fclose(fp);
  return strdup(buf);
}

/* Replace every occurrence of a by b in s (new string). */
static char *replace(const char *s, const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b), n = 0;
  for (const char *p = strstr(s, a); p; p = strstr(p + la, a))
    n++;
  char *r = malloc(strlen(s) + n * lb + 1), *w = r;
  const char *p = s, *q;
  while ((q = strstr(p, a))) {
    memcpy(w, p, (size_t)(q - p));
    w += q - p;
    memcpy(w, b, lb);
    w += lb;
    p = q + la;
  }
  strcpy(w, p);
  return r;
}

/* Write modes_K.yaml (the V3 model with K modes per wing) and its scenario modes_K_s.yaml. */
static void write_variant(int k) {
  char path[1024], buf[64], wings[1024];
  snprintf(path, sizeof path, "%s/models/post_impact_flex.yaml", FLEXMB_SOURCE_DIR);
  char *model = slurp(path);
  snprintf(buf, sizeof buf, "modes: %d", k);
  snprintf(wings, sizeof wings, "modal: %s/models/wings/", FLEXMB_SOURCE_DIR);
  char *m1 = replace(model, "modes: 3", buf);
  char *m2 = replace(m1, "modal: wings/", wings);
  snprintf(path, sizeof path, "modes_%d.yaml", k);
  FILE *fp = fopen(path, "w");
  fputs(m2, fp);
  fclose(fp);
  snprintf(path, sizeof path, "%s/models/scenarios/V3.yaml", FLEXMB_SOURCE_DIR);
  char *scen = slurp(path);
  snprintf(buf, sizeof buf, "model: modes_%d.yaml", k);
  char *s1 = replace(scen, "model: ../post_impact_flex.yaml", buf);
  snprintf(path, sizeof path, "modes_%d_s.yaml", k);
  fp = fopen(path, "w");
  fputs(s1, fp);
  fclose(fp);
  free(model), free(m1), free(m2), free(scen), free(s1);
}

static fmb_status run(fmb_scenario *sc, fmb_method method, double dt, double tf, const char *csv) {
  fmb_run_options ro;
  fmb_run_options_default(&ro);
  ro.method_set = 1, ro.method = method;
  ro.dt_set = 1, ro.dt = dt;
  ro.t_final_set = 1, ro.t_final = tf;
  ro.rtol_set = 1, ro.rtol = 1e-12;
  ro.atol_set = 1, ro.atol = 1e-14;
  if (method == FMB_METHOD_GILL) {
    ro.output_every_set = 1;
    ro.output_every = (int)lround(0.02 / dt); /* rows every 0.02 s */
  } else {
    ro.dt = 0.02;
  }
  fmb_error err;
  fmb_run_report rep;
  return fmb_run_scenario(sc, &ro, csv, &rep, &err);
}

static double col_abs(const char *a, const char *b, const char *col) {
  const char *cols[] = {col};
  fmb_compare_options opt;
  fmb_compare_options_default(&opt);
  opt.columns = cols;
  opt.n_columns = 1;
  fmb_compare_result r;
  fmb_error err;
  if (fmb_compare_files(a, b, &opt, &r, &err) != FMB_OK)
    return NAN;
  double v = r.columns[0].abs_max;
  fmb_compare_result_free(&r);
  return v;
}

/* Gill is of order 4 on V3 (flexible wings): errors at dt 0.02, 0.01, 0.005 against CVODE
 * at rtol 1e-12 over 5 s fall by 2^p with p within 0.5 of 4. Observed orders near 3 or 5
 * would mean a wrong coefficient in eq. 110-111. */
static void test_gill_order(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/scenarios/V3.yaml", FLEXMB_SOURCE_DIR);
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load(path, &err);
  CHECK(sc != NULL);
  if (!sc)
    return;
  CHECK(run(sc, FMB_METHOD_CVODE_BDF, 0.02, 5, "order_ref.csv") == FMB_OK);
  const double dts[3] = {0.02, 0.01, 0.005};
  const char *cols[] = {"theta1", "gamma1", "tip2_y", "tip11_y"};
  double e[3][4];
  for (int i = 0; i < 3; i++) {
    char csv[64];
    snprintf(csv, sizeof csv, "order_%d.csv", i);
    CHECK(run(sc, FMB_METHOD_GILL, dts[i], 5, csv) == FMB_OK);
    for (int c = 0; c < 4; c++)
      e[i][c] = col_abs(csv, "order_ref.csv", cols[c]);
  }
  for (int c = 0; c < 4; c++) {
    double p1 = log2(e[0][c] / e[1][c]), p2 = log2(e[1][c] / e[2][c]);
    printf("Gill order on V3, %-8s: errors %.3e %.3e %.3e (dt 0.02, 0.01, 0.005), observed "
           "orders %.2f %.2f\n",
           cols[c], e[0][c], e[1][c], e[2][c], p1, p2);
    CHECK(fabs(p1 - 4) < 0.5 && fabs(p2 - 4) < 0.5);
  }
  fmb_scenario_free(sc);
}

/* Tip deflection of B2 and B11 against the number of modes per wing. Each wing's tip motion
 * is dominated by its first bending mode; the higher modes add corrections that shrink with
 * their frequency. The runs use CVODE (rtol 1e-12) so that the integrator's error is not part
 * of the comparison. Asserted: the truncation error max_t |tip_k - tip_5| does not increase
 * from k = 1 to k = 4 (measured: 4.5e-3, 2.1e-4, 2.1e-4, 1.2e-5 m for B2) and is nonzero (the
 * number of modes is really applied), and the first mode alone already carries most of the
 * deflection (error below half the peak). */
static void test_modes(void) {
  const char *cols[2] = {"tip2_y", "tip11_y"};
  double peak[2] = {0, 0}, d[6][2];
  for (int k = 5; k >= 1; k--) {
    write_variant(k);
    char spath[64], csv[64], csv5[64];
    snprintf(spath, sizeof spath, "modes_%d_s.yaml", k);
    snprintf(csv, sizeof csv, "modes_%d.csv", k);
    snprintf(csv5, sizeof csv5, "modes_5.csv");
    fmb_error err;
    fmb_scenario *sc = fmb_scenario_load(spath, &err);
    CHECK(sc != NULL);
    if (!sc) {
      char buf[2048];
      fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
      return;
    }
    CHECK(fmb_model_body_nmodes(sc->model, fmb_model_find_body(sc->model, "B2")) == k);
    CHECK(run(sc, FMB_METHOD_CVODE_ADAMS, 0.02, 20, csv) == FMB_OK);
    fmb_scenario_free(sc);
    for (int c = 0; c < 2; c++) {
      d[k][c] = col_abs(csv, csv5, cols[c]);
      if (k == 5) {
        fmb_trace *tr = fmb_trace_load(csv, NULL);
        int ic = tr ? fmb_trace_find(tr, cols[c]) : -1;
        for (long r = 0; ic >= 0 && r < tr->nrows; r++)
          peak[c] = fmax(peak[c], fabs(tr->v[r * tr->ncols + ic]));
        fmb_trace_free(tr);
      }
    }
  }
  for (int c = 0; c < 2; c++) {
    printf("%s: peak %.4e m with 5 modes; max |tip(k) - tip(5)| for k = 1..4:", cols[c], peak[c]);
    for (int k = 1; k <= 4; k++)
      printf(" %.3e", d[k][c]);
    printf(" m\n");
    CHECK(d[4][c] > 0);
    for (int k = 1; k < 4; k++) /* non-increasing: mode 3 hardly moves the tip in y */
      CHECK(d[k + 1][c] <= d[k][c]);
    CHECK(d[1][c] < 0.5 * peak[c]);
  }
}

/* Gill's stability limit: on the imaginary axis |R(i y)| = 1 at y = 2 sqrt(2) for every
 * 4-stage order-4 Runge-Kutta, Gill included. The frequency that matters is the coupled
 * system's highest, not the highest cantilever mode's: the wing hinges turn freely and the
 * base floats, so the wing's root is far from clamped (with 5 modes per wing: 28.0 Hz against
 * the 20.2 Hz of mode 5 of B2). The guard names that frequency; with the guard lifted, Gill
 * stays bounded below 2 sqrt(2) / omega and blows up above it, within 5 %. */
static double max_modal(const char *csv) {
  fmb_trace *tr = fmb_trace_load(csv, NULL);
  double mx = 0;
  for (int c = 0; tr && c < tr->ncols; c++)
    if (tr->names[c][0] == 'a' && strchr(tr->names[c], '_')) /* modal a<body>_<mode> */
      for (long r = 0; r < tr->nrows; r++)
        mx = fmax(mx, fabs(tr->v[r * tr->ncols + c]));
  fmb_trace_free(tr);
  return mx;
}

static void test_stability_limit(void) {
  write_variant(5);
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load("modes_5_s.yaml", &err);
  CHECK(sc != NULL);
  if (!sc)
    return;
  int b2 = fmb_model_find_body(sc->model, "B2");
  double wcant = fmb_model_mode_omega(sc->model, b2, 4);
  /* the guard through the CLI: refused with a clear message and exit code 2 */
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "%s run modes_5_s.yaml -o guard.csv --dt %.6f", FLEXMB_CLI,
           2.5 / wcant);
  CHECK(sh(cmd) == 2);
  CHECK(strstr(out, "too large for the highest vibration of the coupled system") != NULL);
  CHECK(strstr(out, "unstable") != NULL && strstr(out, "use dt <=") != NULL);
  const char *p = strstr(out, "coupled system (");
  double fc = p ? strtod(p + strlen("coupled system ("), NULL) : 0;
  double wc = 2 * M_PI * fc, dt_c = 2 * sqrt(2.0) / wc;
  CHECK(wc > wcant);
  snprintf(cmd, sizeof cmd, "%s run modes_5_s.yaml -o guard.csv --dt %.6f --t-final 0.5 -q",
           FLEXMB_CLI, 0.98 * 2.5 / wc);
  CHECK(sh(cmd) == 0);
  /* on every path: the articulated one forms no Z, and the guard must still see the coupled
   * frequency (fmb_mass_matrix_eval) */
  const char *paths[] = {"articulated", "composite", "jourdain"};
  for (int k = 0; k < 3; k++) {
    snprintf(cmd, sizeof cmd,
             "%s run modes_5_s.yaml -o guard.csv --dt %.6f --t-final 0.5 -q --assembly %s",
             FLEXMB_CLI, 1.02 * 2.5 / wc, paths[k]);
    CHECK(sh(cmd) == 2);
    CHECK(strstr(out, "coupled system (") != NULL);
  }
  /* the adaptive integrators choose their own steps: no guard on their output interval */
  snprintf(cmd, sizeof cmd,
           "%s run modes_5_s.yaml -o guard.csv --dt 0.05 --t-final 0.5 -q --integrator "
           "cvode-bdf",
           FLEXMB_CLI);
  CHECK(sh(cmd) == 0);

  /* bisection, guard lifted, on "bounded over 10 s": every modal coordinate below 1 (the
   * stable runs stay below 0.16; past the limit the growth is exponential) */
  sc->options.max_omega_dt = 1e30;
  double lo = 0.7 * dt_c, hi = 1.3 * dt_c;
  for (int it = 0; it < 8; it++) {
    double dt = 0.5 * (lo + hi);
    fmb_run_options ro;
    fmb_run_options_default(&ro);
    ro.dt_set = 1, ro.dt = dt;
    ro.t_final_set = 1, ro.t_final = 10;
    fmb_run_report rep;
    fmb_status st = fmb_run_scenario(sc, &ro, "stab.csv", &rep, &err);
    int stable = st == FMB_OK && max_modal("stab.csv") < 1.0;
    *(stable ? &lo : &hi) = dt;
  }
  printf("Gill stability, 5 modes per wing: coupled system's highest frequency %.4f Hz "
         "(cantilever mode 5 of B2: %.4f Hz); Gill unstable above dt = %.5f s (omega dt = "
         "%.3f; 2 sqrt(2) / omega = %.5f s); guard refuses dt > %.5f s\n",
         fc, wcant / (2 * M_PI), hi, hi * wc, dt_c, 2.5 / wc);
  CHECK(fabs(hi / dt_c - 1) < 0.05);
  CHECK(hi < 0.8 * 2 * sqrt(2.0) / wcant); /* a guard on the cantilever mode would not do */
  fmb_scenario_free(sc);
}

int main(void) {
  RUN_CASE(test_gill_order());
  RUN_CASE(test_modes());
  RUN_CASE(test_stability_limit());
  TEST_MAIN_END();
}
