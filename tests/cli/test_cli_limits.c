/* flexmb run reports a joint beyond its limits on stderr and in OUT.summary.json, from a model
 * file with the hinge keys `limits: {lower, upper, effort}` and `damping:` (V1 with H5's
 * limits, as tests/run/test_joint_limits.c builds in C). Until the model reader takes those
 * keys the test is skipped (exit 77, ctest's SKIP_RETURN_CODE), saying why. */
#include <stdlib.h>
#include <string.h>

#include "testshell.h"
#include "testutil.h"

/* models/pre_impact_rigid.yaml with H5's limits (and a damping of 0) after its "name: H5". */
static int write_model(const char *path) {
  char src[1024];
  snprintf(src, sizeof src, "%s/models/pre_impact_rigid.yaml", FLEXMB_SOURCE_DIR);
  FILE *in = fopen(src, "r"), *out = fopen(path, "w");
  if (!in || !out)
    return -1;
  char line[1024];
  while (fgets(line, sizeof line, in)) {
    fputs(line, out);
    if (strstr(line, "- name: H5"))
      fputs("    damping: 0\n    limits: {lower: -3, upper: 1.62, effort: 1.5}\n", out);
  }
  fclose(in);
  fclose(out);
  return 0;
}

int main(void) {
  CHECK(write_model("limits_model.yaml") == 0);
  char scen[4096];
  snprintf(scen, sizeof scen, "%s/models/scenarios/V1.yaml", FLEXMB_SOURCE_DIR);
  /* V1 with the model above */
  char cmd[8192], out[20000];
  snprintf(cmd, sizeof cmd,
           "sed 's|^model: .*|model: limits_model.yaml|' %s > limits_scen.yaml && %s run "
           "limits_scen.yaml -o limits_cli.csv --t-final 3 -q",
           scen, FLEXMB_CLI);
  int rc = tu_sh(cmd, "limits_cli.out", out, sizeof out);
  if (rc == 2 && strstr(out, "limits")) {
    fprintf(stderr, "skipped: the model reader does not take limits: yet (%s)\n", out);
    return 77;
  }
  fprintf(stderr, "%s", out);
  CHECK(rc == 0);
  CHECK(strstr(out, "joint H5 left its position limits [-3, 1.62] at t = 1.38 s") != NULL);
  CHECK(strstr(out, "joint H5 exceeded its effort 1.5 at t = 0 s; extreme force 2") != NULL);
  CHECK(strstr(out, "joint H4") == NULL);
  FILE *fp = fopen("limits_cli.summary.json", "r");
  char js[1 << 15] = {0};
  if (fp)
    js[fread(js, 1, sizeof js - 1, fp)] = '\0', fclose(fp);
  CHECK(strstr(js, "\"joint_limits\": [{\"joint\": \"H5\", \"first_time\": 1.38,") != NULL);
  CHECK(strstr(js, "\"effort_exceeded\": [{\"joint\": \"H5\", \"first_time\": 0, \"value\": 2, "
                   "\"effort\": 1.5}]") != NULL);
  /* --stop-at-limits: exit 3 at the first joint beyond */
  snprintf(cmd, sizeof cmd,
           "%s run limits_scen.yaml -o limits_stop.csv --t-final 3 --stop-at-limits", FLEXMB_CLI);
  CHECK(tu_sh(cmd, "limits_cli.out", out, sizeof out) == 3);
  CHECK(strstr(out, "H5") != NULL);
  TEST_MAIN_END();
}
