/* libFuzzer harness: a URDF file (src/io/urdf*.c through fmb_model_load), read from a fixed
 * model file that mounts it on the inertial frame (FUZZ_URDF_MODEL: urdf: [{file, parent:
 * B0}]); the compiler then judges the tree it makes. The model's geometry is read back. */
#include <string.h>

#include "flexmb/files.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char model_path[FMB_PATH_MAX];
  char path[FMB_PATH_MAX];
  fmb_error err;
  if (!model_path[0])
    fuzz_write(FUZZ_URDF_MODEL, (const uint8_t *)fuzz_urdf_model, strlen(fuzz_urdf_model),
               model_path);
  fuzz_write(FUZZ_URDF, data, size, path);
  fmb_model *m = fmb_model_load(model_path, &err);
  if (!m) {
    /* the URDF's own errors name it; a file that cannot be read names the model file */
    fuzz_check_failure("fmb_model_load (urdf)", &err, path, data, size);
    return 0;
  }
  double sum = 0;
  for (int k = 0; k < fmb_model_ngeom(m); k++)
    sum += fmb_model_geom(m, k)->size[0] + fmb_model_geom_body(m, k);
  (void)sum;
  fmb_model_free(m);
  return 0;
}
