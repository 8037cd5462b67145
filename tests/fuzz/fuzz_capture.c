/* libFuzzer harness: a capture scenario (fmb_capture_scenario_load), written to
 * models/scenarios/ beside the shipped one so that `model: ../capture_scene.yaml` resolves. */
#include "flexmb/capture.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[FMB_PATH_MAX];
  fmb_error err;
  fuzz_write(FUZZ_CAPTURE, data, size, path);
  fmb_capture_scenario *sc = fmb_capture_scenario_load(path, &err);
  if (!sc)
    fuzz_check_failure("fmb_capture_scenario_load", &err, path, data, size);
  fmb_capture_scenario_free(sc);
  return 0;
}
