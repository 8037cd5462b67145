/* Loading the Gmsh C API at its first use (gmsh_api.h). */
#include <dlfcn.h>
#include <stddef.h>
#include <string.h>

#include "gmsh_api.h"
#include "util/errors.h"

#ifndef FLEXMB_GMSH_SONAME
#define FLEXMB_GMSH_SONAME "libgmsh.so"
#endif

#define GMSH_FN(n)                                                                                 \
  { "gmsh" #n, offsetof(fe_gmsh_api, n) }
static const struct {
  const char *name;
  size_t off;
} gmsh_fns[] = {GMSH_FN(Free),
                GMSH_FN(Initialize),
                GMSH_FN(Finalize),
                GMSH_FN(Clear),
                GMSH_FN(LoggerGetLastError),
                GMSH_FN(OptionSetNumber),
                GMSH_FN(Open),
                GMSH_FN(ModelGetEntities),
                GMSH_FN(ModelMeshGenerate),
                GMSH_FN(ModelMeshClear),
                GMSH_FN(ModelGetBoundingBox),
                GMSH_FN(ModelAddPhysicalGroup),
                GMSH_FN(ModelSetPhysicalName),
                GMSH_FN(ModelGetPhysicalGroups),
                GMSH_FN(ModelGetPhysicalName),
                GMSH_FN(ModelMeshGetNodes),
                GMSH_FN(ModelMeshGetElementProperties),
                GMSH_FN(ModelMeshGetElements),
                GMSH_FN(ModelGetEntitiesForPhysicalGroup),
                GMSH_FN(ModelMeshGetNodesForPhysicalGroup)};
#undef GMSH_FN

const fe_gmsh_api *fe_gmsh_api_get(const char *file, int line, fmb_error *err) {
  static fe_gmsh_api api;
  static int loaded;
  if (loaded)
    return &api;
  /* kept open to the end of the process: Gmsh holds state across calls */
  void *h = dlopen(FLEXMB_GMSH_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char *why = dlerror();
    fmb_errorf(err, FMB_ERR_INPUT, file, line, "mesh",
               "cannot load the Gmsh library %s to mesh the structure: %s", FLEXMB_GMSH_SONAME,
               why ? why : "unknown error");
    return NULL;
  }
  for (size_t k = 0; k < sizeof gmsh_fns / sizeof gmsh_fns[0]; k++) {
    void *f = dlsym(h, gmsh_fns[k].name);
    if (!f) {
      fmb_errorf(err, FMB_ERR_INPUT, file, line, "mesh",
                 "the Gmsh library %s has no function %s (Gmsh %s or newer is needed)",
                 FLEXMB_GMSH_SONAME, gmsh_fns[k].name, GMSH_API_VERSION);
      dlclose(h);
      return NULL;
    }
    /* POSIX: a dlsym address converts to the function pointer it names */
    memcpy((char *)&api + gmsh_fns[k].off, &f, sizeof f);
  }
  loaded = 1;
  return &api;
}
