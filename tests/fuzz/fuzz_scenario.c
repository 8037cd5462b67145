/* libFuzzer harness: a scenario file (fmb_scenario_load, and fmb_mission_load when it has a
 * mission: section), written to models/scenarios/ beside the shipped scenarios so that its
 * `model: ../<shipped model>.yaml` resolves. The inputs it defines are evaluated once. */
#include <stdlib.h>

#include "flexmb/files.h"
#include "flexmb/mission.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[FMB_PATH_MAX];
  fmb_error err;
  fuzz_write(FUZZ_SCENARIO, data, size, path);
  fmb_scenario *sc = fmb_scenario_load(path, &err);
  if (!sc) {
    fuzz_check_failure("fmb_scenario_load", &err, path, data, size);
    return 0;
  }
  int ny = fmb_model_ny(sc->model), nb = fmb_model_nbody(sc->model);
  double *tau = calloc((size_t)(ny > 0 ? ny : 1), sizeof *tau);
  double *wrench = calloc((size_t)(6 * nb > 0 ? 6 * nb : 1), sizeof *wrench);
  if (tau && wrench)
    fmb_scenario_inputs(0.5 * sc->t_final, sc->state0, tau, wrench, sc);
  free(tau);
  free(wrench);
  if (fmb_scenario_has_mission(sc)) {
    fmb_mission *ms = malloc(sizeof *ms);
    if (ms && fmb_mission_load(sc, ms, &err))
      fuzz_check_failure("fmb_mission_load", &err, path, data, size);
    free(ms);
  }
  fmb_scenario_free(sc);
  return 0;
}
