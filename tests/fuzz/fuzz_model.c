/* libFuzzer harness: a model file (fmb_model_load: fmb_model_spec_load, then the compiler),
 * written beside the shipped models so that `modal: wings/...` finds the trimmed wings. */
#include "flexmb/files.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[FMB_PATH_MAX];
  fmb_error err;
  fuzz_write(FUZZ_MODEL, data, size, path);
  fmb_model *m = fmb_model_load(path, &err);
  if (!m)
    fuzz_check_failure("fmb_model_load", &err, path, data, size);
  fmb_model_free(m);
  return 0;
}
