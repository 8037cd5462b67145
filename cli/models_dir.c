/* Where the CLI finds the shipped models (`flexmb bench` without scenarios, `flexmb
 * --models-dir`). The first directory that holds the models wins:
 *   1. $FLEXMB_MODELS, when set;
 *   2. next to the executable: <dir of /proc/self/exe>/FLEXMB_MODELS_FROM_BIN, i.e.
 *      bin/../share/flexmb/models of an installed flexmb (moved prefixes included);
 *   3. the source tree the CLI was built from (FLEXMB_MODELS_DIR);
 *   4. ./models.
 * A directory holds the models when it has pre_impact_rigid.yaml and scenarios/V1.yaml. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#ifndef FLEXMB_MODELS_DIR
#define FLEXMB_MODELS_DIR "models"
#endif
#ifndef FLEXMB_MODELS_FROM_BIN
#define FLEXMB_MODELS_FROM_BIN "../share/flexmb/models"
#endif

static int holds_models(const char *dir) {
  char p[FMB_PATH_MAX + 64];
  if (snprintf(p, sizeof p, "%s/pre_impact_rigid.yaml", dir) >= (int)sizeof p ||
      access(p, R_OK) != 0)
    return 0;
  if (snprintf(p, sizeof p, "%s/scenarios/V1.yaml", dir) >= (int)sizeof p)
    return 0;
  return access(p, R_OK) == 0;
}

/* <directory of the running executable>/FLEXMB_MODELS_FROM_BIN into buf; 0 if unknown */
static int beside_executable(char *buf, size_t n) {
  char exe[FMB_PATH_MAX];
  ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (len <= 0)
    return 0;
  exe[len] = '\0';
  char *slash = strrchr(exe, '/');
  if (!slash)
    return 0;
  *slash = '\0';
  return snprintf(buf, n, "%s/%s", exe, FLEXMB_MODELS_FROM_BIN) < (int)n;
}

int fmb_cli_models_candidates(char dirs[][FMB_PATH_MAX], const char *why[], int max) {
  int n = 0;
  const char *env = getenv("FLEXMB_MODELS");
  if (n < max && env && *env && snprintf(dirs[n], FMB_PATH_MAX, "%s", env) < FMB_PATH_MAX)
    why[n++] = "$FLEXMB_MODELS";
  if (n < max && beside_executable(dirs[n], FMB_PATH_MAX))
    why[n++] = "beside the executable";
  if (n < max && snprintf(dirs[n], FMB_PATH_MAX, "%s", FLEXMB_MODELS_DIR) < FMB_PATH_MAX)
    why[n++] = "source tree";
  if (n < max && snprintf(dirs[n], FMB_PATH_MAX, "models") < FMB_PATH_MAX)
    why[n++] = "current directory";
  return n;
}

const char *fmb_cli_models_dir(void) {
  static char found[FMB_PATH_MAX];
  char dirs[4][FMB_PATH_MAX];
  const char *why[4];
  int n = fmb_cli_models_candidates(dirs, why, 4);
  for (int k = 0; k < n; k++)
    if (holds_models(dirs[k])) {
      char real[PATH_MAX];
      const char *dir = realpath(dirs[k], real) ? real : dirs[k];
      if (snprintf(found, sizeof found, "%s", dir) >= (int)sizeof found)
        continue;
      return found;
    }
  return NULL;
}
