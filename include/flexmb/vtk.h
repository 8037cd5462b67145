/*
 * flexmb 3-D output: VTK XML PolyData files (.vtp) of a run's frames and one ParaView
 * collection (.pvd) with their times (docs/visualization.md).
 *
 * Each frame is two files in the output folder: bodies_NNNNNN.vtp, every body's surface in the
 * inertial frame (rigid bodies from their geometry, or the box of their inertia; flexible bodies
 * as the surface through their FE nodes, deformed by their modes times the deformation scale),
 * and markers_NNNNNN.vtp (the end-effector path, the body frames, a target's grasp frame,
 * contact points and forces). scene.pvd lists them with the frame times (part 0: bodies,
 * part 1: markers). Written by hand (no VTK library), binary (base64) arrays, Float64 points.
 *
 * The writer allocates when it opens and when it takes a model (fmb_vtk_writer_model); a
 * frame allocates nothing.
 */
#ifndef FLEXMB_VTK_H
#define FLEXMB_VTK_H

#include "flexmb/collision.h"
#include "flexmb/flexmb.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fmb_vtk_options {
  double deform_scale; /* elastic displacements drawn times this (default 1; field data) */
  double frame_length; /* length of the body frames' axes (m, default 0.5; 0: none) */
  double force_scale;  /* contact force arrows, m per N (default 0.02) */
} fmb_vtk_options;

void fmb_vtk_options_default(fmb_vtk_options *o);

/* Shapes that replace the model's geometry of the bodies that carry them (a capture
 * scenario's): shape k sits on compiled body body[k] (-1: B0) at its pose in that body's frame.
 * Shapes on flexible bodies are not drawn (the FE surface is). */
typedef struct fmb_vtk_shapes {
  int n;
  const fmb_shape *shape;
  const int *body;
} fmb_vtk_shapes;

#define FMB_VTK_MAX_CONTACTS 16

/* What a driver adds to a frame (inertial frame): a grasp frame, contact points and forces. */
typedef struct fmb_vtk_marks {
  int has_grasp;
  double grasp_pos[3], grasp_R[9]; /* R: columns the frame's axes */
  int n_contacts;
  double contact_pos[FMB_VTK_MAX_CONTACTS][3];
  double contact_force[FMB_VTK_MAX_CONTACTS][3]; /* N, on the pair's second shape */
} fmb_vtk_marks;

typedef struct fmb_vtk_writer fmb_vtk_writer;

/* Open the folder dir (made if missing) for at most max_frames frames (the end-effector path
 * keeps that many points). NULL on error (I/O: errno's text). */
fmb_vtk_writer *fmb_vtk_writer_open(const char *dir, const fmb_vtk_options *o, long max_frames,
                                    fmb_error *err);
/* The model of the next frames (again after a capture switches the model): builds the meshes.
 * shapes may be NULL (the model's geometry). */
fmb_status fmb_vtk_writer_model(fmb_vtk_writer *w, const fmb_model *m, const fmb_vtk_shapes *shapes,
                                fmb_error *err);
/* One frame at d->t, the kinematics of d current (after fmb_outputs_eval). marks may be NULL. */
fmb_status fmb_vtk_writer_frame(fmb_vtk_writer *w, const fmb_data *d, const fmb_vtk_marks *marks,
                                fmb_error *err);
/* Frames written so far; points and polygons of the current bodies mesh. */
long fmb_vtk_writer_frames(const fmb_vtk_writer *w);
void fmb_vtk_writer_mesh_size(const fmb_vtk_writer *w, int *points, int *cells);
/* Finish the collection file and free the writer (NULL is fine); the status of the last write. */
fmb_status fmb_vtk_writer_close(fmb_vtk_writer *w, fmb_error *err);
/* The same, for a run that completed (complete 1: DIR/scene.pvd) or failed (0: the frames so
 * far in DIR/scene.partial.pvd, and an earlier run's scene.pvd removed). */
fmb_status fmb_vtk_writer_finish(fmb_vtk_writer *w, int complete, fmb_error *err);

#ifdef __cplusplus
}
#endif

#endif
