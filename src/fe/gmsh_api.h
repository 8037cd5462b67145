/* The Gmsh C API (gmshc.h), loaded at its first use rather than linked. Linking libgmsh
 * brings some 90 shared libraries (OpenCASCADE, FLTK, ...) into every process of flexmb, and
 * relocating them costs about 90 million cycles at each start (LD_DEBUG=statistics), which
 * every `flexmb run` and every case of a sweep paid without meshing anything. */
#ifndef FLEXMB_FE_GMSH_API_H
#define FLEXMB_FE_GMSH_API_H

#include <gmshc.h>

#include "flexmb/flexmb.h"

/* The functions of gmshc.h that gmsh_mesh.c calls, by their names without the prefix. */
typedef struct fe_gmsh_api {
  __typeof__(gmshFree) *Free;
  __typeof__(gmshInitialize) *Initialize;
  __typeof__(gmshFinalize) *Finalize;
  __typeof__(gmshClear) *Clear;
  __typeof__(gmshLoggerGetLastError) *LoggerGetLastError;
  __typeof__(gmshOptionSetNumber) *OptionSetNumber;
  __typeof__(gmshOpen) *Open;
  __typeof__(gmshModelGetEntities) *ModelGetEntities;
  __typeof__(gmshModelMeshGenerate) *ModelMeshGenerate;
  __typeof__(gmshModelMeshClear) *ModelMeshClear;
  __typeof__(gmshModelGetBoundingBox) *ModelGetBoundingBox;
  __typeof__(gmshModelAddPhysicalGroup) *ModelAddPhysicalGroup;
  __typeof__(gmshModelSetPhysicalName) *ModelSetPhysicalName;
  __typeof__(gmshModelGetPhysicalGroups) *ModelGetPhysicalGroups;
  __typeof__(gmshModelGetPhysicalName) *ModelGetPhysicalName;
  __typeof__(gmshModelMeshGetNodes) *ModelMeshGetNodes;
  __typeof__(gmshModelMeshGetElementProperties) *ModelMeshGetElementProperties;
  __typeof__(gmshModelMeshGetElements) *ModelMeshGetElements;
  __typeof__(gmshModelGetEntitiesForPhysicalGroup) *ModelGetEntitiesForPhysicalGroup;
  __typeof__(gmshModelMeshGetNodesForPhysicalGroup) *ModelMeshGetNodesForPhysicalGroup;
} fe_gmsh_api;

/* The API, loaded once from the Gmsh library found at build time (FLEXMB_GMSH_SONAME); NULL
 * with err set (at file, line: the structure file's mesh entry) when it cannot be loaded.
 * Not thread-safe, like Gmsh itself. */
const fe_gmsh_api *fe_gmsh_api_get(const char *file, int line, fmb_error *err);

#endif
