/* libFuzzer harness: a study file (format: flexmb-study, src/study/study_file.c through
 * fmb_study_load), written to models/studies/ of the work tree so that the shipped studies'
 * `scenario: ../scenarios/...` resolves (the shipped scenarios are copied there). Nothing
 * runs: the cases are expanded and their ids made. */
#include <string.h>

#include "flexmb/study.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[FMB_PATH_MAX], id[FMB_STUDY_ID];
  fmb_error err;
  fuzz_write(FUZZ_STUDY, data, size, path);
  fmb_study *st = fmb_study_load(path, &err);
  if (!st) {
    fuzz_check_failure("fmb_study_load", &err, path, data, size);
    return 0;
  }
  size_t sum = 0;
  for (int i = 0; i < st->n_cases; i++) {
    fmb_study_case_id(st, i, id, sizeof id);
    sum += strlen(id);
    for (int k = 0; k < st->n_params; k++)
      sum += strlen(st->values[(size_t)i * (size_t)st->n_params + (size_t)k]);
  }
  (void)sum;
  fmb_study_free(st);
  return 0;
}
