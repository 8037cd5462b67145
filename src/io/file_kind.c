/* What a file is, and the files it names besides itself. */
#include <stddef.h>

#include "flexmb/files.h"
#include "io/yaml_read.h"
#include "util/output_file.h"

int fmb_structure_inputs(const char *path, fmb_file_list *l) {
  fmb_yaml y = {path, NULL, NULL, NULL, NULL};
  fmb_error err;
  struct fy_node *root;
  int rc = 0;
  if (fmb_yaml_open(&y, path, &err, &root) != FMB_OK)
    return 0;
  static const char *const kinds[] = {"geo", "msh", "step"};
  for (int k = 0; k < 3 && !rc; k++) {
    struct fy_node *n = fmb_yaml_get(root, kinds[k], NULL);
    char rel[FMB_PATH_MAX], mesh[FMB_PATH_MAX];
    if (n && fmb_yaml_string(&y, n, 0, "", kinds[k], rel, sizeof rel) == FMB_OK &&
        fmb_path_join_dir(path, rel, mesh, sizeof mesh) == 0)
      rc = fmb_file_list_add(l, mesh, "the structure's mesh source");
  }
  fmb_yaml_close(&y);
  return rc;
}
