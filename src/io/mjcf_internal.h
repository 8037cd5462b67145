/* The MJCF writer's pieces (internal): number and name text (mjcf_export.c) and the bodies'
 * geometry (mjcf_geoms.c). */
#ifndef FLEXMB_IO_MJCF_INTERNAL_H
#define FLEXMB_IO_MJCF_INTERNAL_H

#include <stdio.h>

#include "flexmb/files.h"

/* x with the fewest digits (15 to 17) that read back to x exactly. */
const char *fmbi_mjcf_num(char buf[32], double x);
void fmbi_mjcf_put3(FILE *fp, const double v[3]);
/* A name as XML attribute text, always well-formed: the five reserved characters escaped, tab,
 * newline and carriage return as references, what XML 1.0 cannot hold (other control
 * characters, bytes that are not UTF-8) as U+FFFD. */
void fmbi_mjcf_put_name(FILE *fp, const char *s);
/* Unit quaternion [w x y z] of a rotation matrix (row-major), w >= 0. */
void fmbi_mjcf_mat_to_quat(const double R[9], double q[4]);

/* The <asset> section of the meshes MuJoCo can read (nothing if there are none), and a
 * warning through o->warn for each mesh it cannot (not found, package://, a format MuJoCo
 * does not read). */
void fmbi_mjcf_put_assets(FILE *fp, const fmb_model *m, const fmb_mjcf_options *o);
/* The <geom>s of compiled body b (-1: B0, in <worldbody>) at indentation ind; the number
 * written, meshes skipped not counted. */
int fmbi_mjcf_put_geoms(FILE *fp, const fmb_model *m, int b, int ind);

#endif
