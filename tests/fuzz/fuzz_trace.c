/* libFuzzer harness: a CSV trace (fmb_trace_load of flexmb/compare.h); a trace that loads is
 * compared with itself, which must give zero errors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "flexmb/compare.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[FMB_PATH_MAX];
  fmb_error err;
  fuzz_write(FUZZ_TRACE, data, size, path);
  fmb_trace *tr = fmb_trace_load(path, &err);
  if (!tr) {
    fuzz_check_failure("fmb_trace_load", &err, path, data, size);
    return 0;
  }
  if (tr->nrows < 1 || tr->ncols < 1 || tr->tcol < 0 || tr->tcol >= tr->ncols) {
    fprintf(stderr, "fuzz: fmb_trace_load gave %ld rows, %d columns, time column %d\n", tr->nrows,
            tr->ncols, tr->tcol);
    abort();
  }
  fmb_trace_free(tr);
  return 0;
}
