/* Regression of `flexmb run` (Gill, eq. 110-111) on V1, V2, V3 against the CVODE reference
 * traces tests/ref/V*.csv (tools/gen_refs.sh), through the compare library and the
 * `flexmb compare` CLI (src/run/compare.c, cli/cmd_compare.c).
 *
 * The tolerances are derived from the measured Gill error, not chosen to pass. Gill is of
 * order 4: its global error is e(h) = C h^4 + D h^5 + ..., so the errors measured at
 * h = 0.01 and h = 0.005 stand in the ratio e(0.01)/e(0.005) = 16 (1 + D h / C + ...).
 * Measured when the references were made (docs/verification.md), the ratio of the error
 * maxima of the column groups is 14.5-21 at h = 0.01/0.005, and the same at 0.005/0.0025,
 * so the h^5 term is below ~30 % here; the reference's own error (CVODE BDF against Adams,
 * both at rtol 1e-13) is 30 to 600 times below e(0.005). The test asserts, per group of
 * columns (joint angles, base position, base attitude, tip deflections) with
 * e = max over the group of Δx_max % (eq. 115):
 *   16 / 1.5 <= e(0.01) / e(0.005) <= 16 * 1.5,
 * and runs `flexmb compare` on the dt = 0.01 output with, for every column of a group,
 *   --tol-percent 1.5 * 16 * e(0.005),
 * the dt = 0.01 error the h^4 law implies from the dt = 0.005 run, with the safety factor
 * 1.5: it covers the h^5 term and the maximum over time falling on a different peak at the
 * two steps, and still rejects an integrator of order 3 (ratio 8) or 5 (32), a change of
 * the dynamics (both runs then differ from the reference by the same amount: ratio ~1) and
 * a reference that no longer matches the model. (Per group rather than per column: a column
 * that hardly moves, such as V2's base attitude, has errors near the reference's own.) As a
 * control, the same comparison with 8 * e(0.005), the bound of an order-3 law, must exit 1. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/compare.h"
#include "testshell.h"
#include "testutil.h"

static int sh(const char *cmd) {
  return tu_sh(cmd, "regression_out.txt", NULL, 0);
}

enum { NGROUP = 4 };
static const char *group_name[NGROUP] = {"joint angles", "base position", "base attitude",
                                         "tip deflection"};
static const char *group_cols[NGROUP][8] = {
    {"theta1", "theta2", "theta3", "theta4", "theta5", "theta6", "theta7", NULL},
    {"x1", "y1", "z1", NULL},
    {"alpha1", "beta1", "gamma1", NULL},
    {"tip2_y", "tip11_y", NULL}};

static void regress(const char *v, int flexible) {
  char cmd[4096], ref[1024], a1[64], a2[64];
  snprintf(ref, sizeof ref, "%s/tests/ref/%s.csv", FLEXMB_SOURCE_DIR, v);
  snprintf(a1, sizeof a1, "reg_%s_h01.csv", v);
  snprintf(a2, sizeof a2, "reg_%s_h005.csv", v);
  snprintf(cmd, sizeof cmd, "%s run %s/models/scenarios/%s.yaml -o %s -q", FLEXMB_CLI,
           FLEXMB_SOURCE_DIR, v, a1);
  CHECK(sh(cmd) == 0);
  snprintf(cmd, sizeof cmd, "%s run %s/models/scenarios/%s.yaml -o %s -q --dt 0.005 --every 2",
           FLEXMB_CLI, FLEXMB_SOURCE_DIR, v, a2);
  CHECK(sh(cmd) == 0);

  const char *cols[32];
  int ncols = 0;
  for (int g = 0; g < NGROUP - !flexible; g++)
    for (int k = 0; group_cols[g][k]; k++)
      cols[ncols++] = group_cols[g][k];
  fmb_compare_options opt;
  fmb_compare_options_default(&opt);
  opt.columns = cols;
  opt.n_columns = ncols;
  fmb_compare_result r1, r2;
  fmb_error err;
  fmb_status s1 = fmb_compare_files(a1, ref, &opt, &r1, &err);
  CHECK(s1 == FMB_OK);
  fmb_status s2 = fmb_compare_files(a2, ref, &opt, &r2, &err);
  CHECK(s2 == FMB_OK);
  if (s1 != FMB_OK || s2 != FMB_OK) {
    char buf[2048];
    fprintf(stderr, "%s: %s\n", v, fmb_error_format(&err, buf, sizeof buf));
    fmb_compare_result_free(&r1);
    return;
  }
  /* same grid subsampled: compared at the reference's 401 times, no interpolation */
  CHECK(!r1.interpolated && r1.n_points == 401);
  CHECK(!r2.interpolated && r2.n_points == 401);

  double e2g[NGROUP] = {0};
  for (int g = 0; g < NGROUP - !flexible; g++) {
    double e1 = 0, e2 = 0;
    for (int k = 0; group_cols[g][k]; k++) {
      const fmb_compare_column *c1 = fmb_compare_find(&r1, group_cols[g][k]);
      const fmb_compare_column *c2 = fmb_compare_find(&r2, group_cols[g][k]);
      CHECK(c1 && c2);
      if (!c1 || !c2)
        continue;
      if (c1->rel_max_percent > e1)
        e1 = c1->rel_max_percent;
      if (c2->rel_max_percent > e2)
        e2 = c2->rel_max_percent;
    }
    double ratio = e1 / e2;
    e2g[g] = e2;
    printf("%s %-15s: max rel error %.3e %% (dt 0.01), %.3e %% (dt 0.005), ratio %.2f\n", v,
           group_name[g], e1, e2, ratio);
    CHECK(e2 > 0);
    CHECK(ratio >= 16.0 / 1.5 && ratio <= 16.0 * 1.5);
  }

  /* the same bounds through the CLI, per column */
  for (int control = 0; control < 2; control++) {
    double factor = control ? 8.0 : 1.5 * 16.0;
    int len = snprintf(cmd, sizeof cmd, "%s compare %s %s --tol-percent ", FLEXMB_CLI, a1, ref);
    for (int g = 0, first = 1; g < NGROUP - !flexible; g++)
      for (int k = 0; group_cols[g][k]; k++, first = 0)
        len += snprintf(cmd + len, sizeof cmd - (size_t)len, "%s%s=%.6e", first ? "" : ",",
                        group_cols[g][k], factor * e2g[g]);
    int rc = sh(cmd);
    printf("%s: flexmb compare dt 0.01 vs ref, tol = %g x error(dt 0.005): exit %d\n", v, factor,
           rc);
    CHECK(rc == (control ? 1 : 0));
  }
  fmb_compare_result_free(&r1);
  fmb_compare_result_free(&r2);
}

int main(void) {
  RUN_CASE(regress("V1", 0));
  RUN_CASE(regress("V2", 0));
  RUN_CASE(regress("V3", 1));
  TEST_MAIN_END();
}
