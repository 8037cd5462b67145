/* libFuzzer harness: a structure file (format: flexmb-structure, src/fe/structure_file.c
 * through fe_structure_read): the reading alone, no meshing (the mesh source it names is only
 * resolved, never opened, so no .geo runs). The groups and materials read are walked. */
#include <string.h>

#include "fe/structure.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[FMB_PATH_MAX];
  fmb_error err;
  fe_structure s;
  fuzz_write(FUZZ_STRUCTURE, data, size, path);
  if (fe_structure_read(path, &s, &err) != FMB_OK) {
    fuzz_check_failure("fe_structure_read", &err, path, data, size);
    return 0;
  }
  size_t sum = strlen(s.mesh_file);
  for (int i = 0; i < s.n_groups; i++)
    sum += strlen(s.groups[i].name) + (size_t)s.groups[i].line;
  (void)sum;
  fe_structure_free(&s);
  return 0;
}
