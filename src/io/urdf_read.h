/* URDF robot descriptions into a model spec (internal; docs/file_formats.md, "URDF"). The
 * model reader calls it for each entry of a model file's urdf: list. */
#ifndef FLEXMB_IO_URDF_READ_H
#define FLEXMB_IO_URDF_READ_H

#include "flexmb/flexmb.h"

/* One entry of urdf: in a model file. */
typedef struct fmbi_urdf_entry {
  char path[FMB_PATH_MAX];   /* the URDF file, resolved relative to the model file */
  char parent[FMB_NAME_MAX]; /* the body the root link is welded to ("B0": inertial frame) */
  double R[9], p[3];         /* the root link's frame in the parent's: x_P = R x_L + p */
  char prefix[FMB_NAME_MAX]; /* put before every link and joint name */
  int line;                  /* the entry's line in the spec's file (the root weld's line) */
} fmbi_urdf_entry;

/* Read e->path and append its links (bodies), joints (hinges), the root link's weld to
 * e->parent (a fixed hinge "weld_<root link>") and the links' <visual> and <collision>
 * shapes (geoms) to spec, which owns them; the file becomes one of spec->sources and the
 * reader's warnings go to spec->warnings. Errors name the URDF file, the line and the link or
 * joint; a file that cannot be read is FMB_ERR_IO. */
fmb_status fmbi_urdf_append(fmb_model_spec *spec, const fmbi_urdf_entry *e, fmb_error *err);

/* URDF's roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll), row-major. */
void fmbi_urdf_rpy(const double rpy[3], double R[9]);

/* Append a warning (status FMB_OK, located) to spec->warnings; dropped if out of memory. */
void fmbi_spec_warn(fmb_model_spec *spec, const char *file, int line, const char *where,
                    const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

#endif
