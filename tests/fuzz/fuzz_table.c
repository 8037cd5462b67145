/* libFuzzer harness: the CSV table of a scenario's tabulated inputs, read by fmb_scenario_load
 * from a fixed scenario on the rigid pre-impact model (fuzz_table_scenario: H4 reads column
 * tau, H5 the first value column); the signals that load are evaluated inside and outside
 * their time range. */
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char sc_path[FMB_PATH_MAX];
  char path[FMB_PATH_MAX];
  fmb_error err;
  if (!sc_path[0])
    fuzz_write(FUZZ_TABLE_SCENARIO, (const uint8_t *)fuzz_table_scenario,
               strlen(fuzz_table_scenario), sc_path);
  fuzz_write(FUZZ_TABLE, data, size, path);
  fmb_scenario *sc = fmb_scenario_load(sc_path, &err);
  if (!sc) {
    /* the table's own errors name the CSV; a missing column names the scenario */
    fuzz_check_failure("fmb_scenario_load (table)", &err, path, data, size);
    return 0;
  }
  int ny = fmb_model_ny(sc->model), nb = fmb_model_nbody(sc->model);
  double *tau = calloc((size_t)ny, sizeof *tau), *wrench = calloc((size_t)(6 * nb), sizeof *wrench);
  const double times[] = {-1e300, -1, 0, 0.25, 1, 1e300};
  for (int i = 0; tau && wrench && i < (int)(sizeof times / sizeof *times); i++)
    fmb_scenario_inputs(times[i], sc->state0, tau, wrench, sc);
  free(tau);
  free(wrench);
  fmb_scenario_free(sc);
  return 0;
}
