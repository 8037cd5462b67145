/* A loop of one's own against `flexmb run`: the post-impact flexible model stepped from C with
 * its torques and the base's wrench held in fmb_data_ctrl / fmb_data_ctrl_wrench, and the
 * command run on a scenario with the same constant inputs, agree in every CSV column read
 * through fmb_column_value, bit for bit, at every one of 100 steps: the library's defaults
 * and stepping rule are the command's. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexmb/compare.h"
#include "flexmb/files.h"
#include "flexmb/run.h"
#include "testutil.h"

#define NSTEPS 100
#define DT 0.01

static const struct {
  const char *hinge, *coord;
  double tau;
} torques[] = {{"H4", "theta1", 10}, {"H5", "theta2", 2},  {"H6", "theta3", -3},
               {"H7", "theta4", 5},  {"H8", "theta5", -4}, {"H10", "theta7", 5}};
static const double base_wrench[6] = {1.5, -0.5, 0, 0, 0.25, 2};

static void write_scenario(const char *path, int with_wrench) {
  FILE *fp = fopen(path, "w");
  CHECK(fp != NULL);
  if (!fp)
    return;
  fprintf(fp,
          "format: flexmb-scenario\nversion: 1\nmodel: %s/models/post_impact_flex.yaml\n"
          "t_final: %g\ndt: %g\nintegrator: gill\noutput_every: 1\ninitial:\n"
          "  theta1_deg: 60\n  theta2_deg: 90\n  theta4_deg: -60\n  theta6_deg: -30\n"
          "  theta7_deg: 110\ninputs:\n",
          FLEXMB_SOURCE_DIR, NSTEPS * DT, DT);
  for (size_t k = 0; k < sizeof torques / sizeof torques[0]; k++)
    fprintf(fp, "  %s: %.17g\n", torques[k].hinge, torques[k].tau);
  if (with_wrench)
    fprintf(fp, "  B1: {force: [%.17g, %.17g, %.17g], torque: [%.17g, %.17g, %.17g]}\n",
            base_wrench[0], base_wrench[1], base_wrench[2], base_wrench[3], base_wrench[4],
            base_wrench[5]);
  fclose(fp);
}

/* every column of the CLI's row against fmb_column_value on d; the count of values that
 * differ in any bit, the largest relative difference in *rel */
static int compare_row(const fmb_model *m, fmb_data *d, const fmb_trace *tr, long row,
                       double *rel) {
  int bad = 0;
  for (int c = 0; c < tr->ncols; c++) {
    double v = NAN, ref = tr->v[row * tr->ncols + c];
    fmb_error err;
    if (fmb_column_value(m, d, tr->names[c], &v, &err) != FMB_OK) {
      fprintf(stderr, "column %s: %s\n", tr->names[c], err.msg);
      bad++;
      continue;
    }
    if (v != ref) {
      double r = fabs(v - ref) / fmax(fabs(ref), 1e-300);
      if (r > *rel)
        *rel = r;
      if (bad++ < 5)
        fprintf(stderr, "row %ld (t = %g), %s: C %.17g, flexmb run %.17g\n", row,
                tr->v[row * tr->ncols + tr->tcol], tr->names[c], v, ref);
    }
  }
  return bad;
}

static void test_loop_vs_run(int with_wrench) {
  char dir[] = "/tmp/flexmb_loop_vs_run_XXXXXX", yaml[600], csv[600], cmd[2000];
  CHECK(mkdtemp(dir) != NULL);
  snprintf(yaml, sizeof yaml, "%s/const.yaml", dir);
  snprintf(csv, sizeof csv, "%s/const.csv", dir);
  write_scenario(yaml, with_wrench);
  snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' -q", FLEXMB_CLI, yaml, csv);
  CHECK(system(cmd) == 0);
  fmb_error err;
  fmb_trace *tr = fmb_trace_load(csv, &err);
  fmb_scenario *sc = fmb_scenario_load(yaml, &err); /* its initial state, read the same way */
  CHECK(tr != NULL && sc != NULL);
  if (!tr || !sc) {
    fmb_trace_free(tr);
    fmb_scenario_free(sc);
    return;
  }
  CHECK(tr->nrows == NSTEPS + 1);
  const fmb_model *m = sc->model;
  fmb_data *d = fmb_data_create(m, NULL, &err);
  fmb_stepper *gill = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  memcpy(fmb_data_state(d), sc->state0, sizeof(double) * (size_t)fmb_model_nstate(m));
  double *ctrl = fmb_data_ctrl(d);
  for (size_t k = 0; k < sizeof torques / sizeof torques[0]; k++) {
    int iy = fmb_model_find_coord(m, torques[k].coord);
    CHECK(iy >= 0);
    if (iy >= 0)
      ctrl[iy] = torques[k].tau;
  }
  if (with_wrench)
    memcpy(fmb_data_ctrl_wrench(d), base_wrench, sizeof base_wrench);
  int bad = 0;
  double rel = 0;
  for (long k = 0; k <= NSTEPS && k < tr->nrows; k++) {
    if (k > 0 && fmb_step(m, d, gill, DT, &err) != FMB_OK) {
      CHECK(!"fmb_step failed");
      break;
    }
    bad += compare_row(m, d, tr, k, &rel);
  }
  printf("%s: %d of %ld values differ from flexmb run's CSV (largest relative difference "
         "%.3g)\n",
         with_wrench ? "torques and base wrench" : "torques", bad, (NSTEPS + 1L) * tr->ncols, rel);
  CHECK(bad == 0);
  fmb_stepper_free(gill);
  fmb_data_free(d);
  fmb_scenario_free(sc);
  fmb_trace_free(tr);
  remove(yaml);
  remove(csv);
  char summary[620];
  snprintf(summary, sizeof summary, "%s/const.summary.json", dir);
  remove(summary);
  rmdir(dir);
}

int main(void) {
  RUN_CASE(test_loop_vs_run(0));
  RUN_CASE(test_loop_vs_run(1));
  TEST_MAIN_END();
}
