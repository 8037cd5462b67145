/* The VTK writer's parts (internal to src/io/): the bodies mesh of a model (vtk_mesh.c) and
 * the files (vtk_write.c, flexmb/vtk.h). */
#ifndef FLEXMB_IO_VTK_INTERNAL_H
#define FLEXMB_IO_VTK_INTERNAL_H

#include "flexmb/vtk.h"

/* The bodies of a model as points fixed in their bodies (or FE nodes) and polygons. Point k
 * is on compiled body body[k] (-1: B0) at local[k] in its frame; a flexible body's point is
 * its FE node node[k] (else -1), moved by the modes. Cells: vertices (single points) first,
 * then polygons, as VTK PolyData orders its cells. */
typedef struct fmbi_vtk_mesh {
  int np, cap_p;
  int *body, *node;
  double *local; /* [np][3] */
  int nverts, cap_v;
  int *vert; /* [nverts] point of each vertex cell */
  int *vert_body;
  int npolys, cap_c, nconn, cap_n;
  int *conn;      /* [nconn] */
  int *offs;      /* [npolys] end of each polygon in conn (VTK's offsets) */
  int *poly_body; /* [npolys] */
  int nflex_grid; /* flexible bodies drawn as a surface (the others as their nodes) */
} fmbi_vtk_mesh;

/* Build the mesh of m (shapes: see fmb_vtk_shapes); FMB_ERR_NOMEM on failure. */
fmb_status fmbi_vtk_mesh_build(fmbi_vtk_mesh *mesh, const fmb_model *m,
                               const fmb_vtk_shapes *shapes, fmb_error *err);
void fmbi_vtk_mesh_free(fmbi_vtk_mesh *mesh);

#endif
