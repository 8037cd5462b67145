/* A URDF link's <inertial>: <mass value>, <origin xyz rpy> (the centroid and the axes of the
 * inertia frame in the link frame) and <inertia ixx ixy ixz iyy iyz izz> (about the centroid,
 * in those axes). The body's centroid is the origin's xyz and its inertia, in the link frame,
 *   I_link = R I R^T,  R = Rz(yaw) Ry(pitch) Rx(roll)
 * (the inertia frame's axes are R's columns in the link frame: x_link = R x_inertial). Without
 * <inertial> the link is massless: a frame, accepted only welded (fmb_model_compile). */
#include <math.h>
#include <string.h>

#include "io/urdf_internal.h"
#include "util/vec3.h"

/* The six entries, symmetric. What they may be (positive definite with mass, a mass
 * distribution's) the compiler judges, at this element's line (compile_mass.c). */
static fmb_status read_inertia(urdf_ctx *c, xmlNodePtr in, const char *where, double I[9]) {
  static const char *const attr[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  static const int idx[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (int k = 0; k < 6; k++) {
    double v;
    fmb_status st = urdf_numbers(c, in, attr[k], 1, &v, NULL, where);
    if (st)
      return st;
    I[3 * idx[k][0] + idx[k][1]] = I[3 * idx[k][1] + idx[k][0]] = v;
  }
  return FMB_OK;
}

fmb_status urdf_inertial(urdf_ctx *c, xmlNodePtr link, const char *where, fmb_body_spec *b) {
  static const char *const known[] = {"origin", "mass", "inertia", NULL};
  static const char *const none[] = {NULL};
  xmlNodePtr in, mass, inertia;
  fmb_status st = urdf_child(c, link, "inertial", where, &in);
  b->mass = 0;
  memset(b->inertia, 0, sizeof b->inertia);
  v3_set(b->com, 0, 0, 0);
  if (st || !in)
    return st;
  if ((st = urdf_check_children(c, in, where, known, none)) ||
      (st = urdf_child(c, in, "mass", where, &mass)) ||
      (st = urdf_child(c, in, "inertia", where, &inertia)))
    return st;
  if (!mass)
    return urdf_fail(c, in, where, "<inertial> needs <mass value=\"...\">");
  if (!inertia)
    return urdf_fail(c, in, where, "<inertial> needs <inertia ixx ixy ixz iyy iyz izz> (all six)");
  if ((st = urdf_check_children(c, mass, where, none, none)) ||
      (st = urdf_check_children(c, inertia, where, none, none)) ||
      (st = urdf_numbers(c, mass, "value", 1, &b->mass, NULL, where)))
    return st;
  b->mass_line = urdf_line(mass);
  b->inertia_line = urdf_line(inertia);
  if (b->mass < 0)
    return urdf_fail(c, mass, where, "mass must be >= 0, got %.17g", b->mass);
  double Ii[9], R[9], RI[9];
  if ((st = read_inertia(c, inertia, where, Ii)) || (st = urdf_origin(c, in, where, b->com, R)))
    return st;
  m3_mul(RI, R, Ii);
  m3_mul_bt(b->inertia, RI, R); /* R I R^T, symmetric up to rounding: made exactly so */
  for (int r = 0; r < 3; r++)
    for (int k = r + 1; k < 3; k++)
      b->inertia[3 * r + k] = b->inertia[3 * k + r] =
          0.5 * (b->inertia[3 * r + k] + b->inertia[3 * k + r]);
  return FMB_OK;
}
