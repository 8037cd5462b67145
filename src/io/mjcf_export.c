/* The rigid part of a compiled model as MuJoCo MJCF (XML), loadable by MuJoCo 2.2 and later.
 *
 * Mapping (conventions §3). Hinge j with parent i has A_0j = A_0i D_j0 Rot(h, q_j) and
 * r_j = r_i + A_0i p_ij + A_0j a_j (revolute; a prismatic hinge adds A_0j h q_j and turns
 * nothing), so at q_j = 0 the child frame sits at p_ij + D_j0 a_j in the parent frame with
 * orientation D_j0, and it turns about its axis h (child frame; Rot(h, q) leaves h unchanged)
 * through the hinge point, which is at -a_j in the child frame:
 *   <body pos="p + D0 a" quat="quat(D0)"> <joint type="hinge" pos="-a" axis="h"/>
 * A prismatic hinge is a slide joint along h; the free hinge (parent B0) a <freejoint/> whose
 * qpos is [r; quat(A_01)] and whose angular velocity is in the body frame (MuJoCo's). Fixed
 * hinges are merged by the compiler: the composite is one body. The body's mass, centroid and
 * inertia about the centroid (body frame) are <inertial pos quat mass diaginertia>: I = V D V^T
 * (fmbi_sym3_eigen, exact to rounding), quat = quat(V), diaginertia = D, which MuJoCo keeps as
 * they are (body_iquat, body_inertia); fullinertia would have MuJoCo diagonalize I itself, to
 * about 1e-8 relative only. A diagonal I gives quat 1 0 0 0 and its diagonal. A flexible body
 * is its undeformed rigid equivalent (a = 0: fmb_model_body_com, fmb_model_body_inertia).
 * Joint damping is damping= (the generalized force -c q̇ of both); limits are range= with
 * limited="true". Zero gravity, contacts off, RK4. The geometry: mjcf_geoms.c. */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "io/mjcf_internal.h"
#include "util/errors.h"
#include "util/output_file.h"
#include "util/sym3_eigen.h"

void fmb_mjcf_options_default(fmb_mjcf_options *o) {
  memset(o, 0, sizeof *o);
  o->timestep = 1e-3;
}

const char *fmbi_mjcf_num(char buf[32], double x) {
  for (int p = 15; p <= 17; p++) {
    snprintf(buf, 32, "%.*g", p, x);
    if (strtod(buf, NULL) == x)
      break;
  }
  return buf;
}

void fmbi_mjcf_put3(FILE *fp, const double v[3]) {
  char a[32], b[32], c[32];
  fprintf(fp, "%s %s %s", fmbi_mjcf_num(a, v[0]), fmbi_mjcf_num(b, v[1]), fmbi_mjcf_num(c, v[2]));
}

/* The length of the UTF-8 sequence of a character XML 1.0 allows at s (0: none, an invalid
 * or overlong sequence, a surrogate, U+FFFE, U+FFFF; or a control character other than tab,
 * newline and carriage return, which no XML 1.0 document can hold even as a reference). */
static int xml_char_len(const unsigned char *s) {
  unsigned c = s[0];
  if (c < 0x80)
    return c >= 0x20 || c == '\t' || c == '\n' || c == '\r';
  int n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  for (int k = 1; k < n; k++)
    if ((s[k] & 0xC0) != 0x80)
      return 0;
  if ((c == 0xE0 && s[1] < 0xA0) || (c == 0xED && s[1] > 0x9F) || (c == 0xF0 && s[1] < 0x90) ||
      (c == 0xF4 && s[1] > 0x8F) || (c == 0xEF && s[1] == 0xBF && s[2] >= 0xBE))
    return 0;
  return n;
}

void fmbi_mjcf_put_name(FILE *fp, const char *s) {
  const unsigned char *u = (const unsigned char *)s;
  while (*u) {
    int n = xml_char_len(u);
    if (!n) { /* not representable: U+FFFD, the replacement character, keeps the file XML */
      fputs("\xEF\xBF\xBD", fp);
      u++;
      continue;
    }
    switch (*u) {
    case '&':
      fputs("&amp;", fp);
      break;
    case '<':
      fputs("&lt;", fp);
      break;
    case '>':
      fputs("&gt;", fp);
      break;
    case '"':
      fputs("&quot;", fp);
      break;
    case '\'':
      fputs("&apos;", fp);
      break;
    case '\t': /* kept as references: an attribute's raw whitespace reads back as a space */
    case '\n':
    case '\r':
      fprintf(fp, "&#%d;", *u);
      break;
    default:
      fwrite(u, 1, (size_t)n, fp);
    }
    u += n;
  }
}

/* Unit quaternion [w x y z] of a rotation matrix (row-major), Shepperd's method, w >= 0. */
void fmbi_mjcf_mat_to_quat(const double R[9], double q[4]) {
  double tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    double s = 2.0 * sqrt(1.0 + tr);
    q[0] = 0.25 * s, q[1] = (R[7] - R[5]) / s, q[2] = (R[2] - R[6]) / s, q[3] = (R[3] - R[1]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    double s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
    q[0] = (R[7] - R[5]) / s, q[1] = 0.25 * s, q[2] = (R[1] + R[3]) / s, q[3] = (R[2] + R[6]) / s;
  } else if (R[4] > R[8]) {
    double s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
    q[0] = (R[2] - R[6]) / s, q[1] = (R[1] + R[3]) / s, q[2] = 0.25 * s, q[3] = (R[5] + R[7]) / s;
  } else {
    double s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
    q[0] = (R[3] - R[1]) / s, q[1] = (R[2] + R[6]) / s, q[2] = (R[5] + R[7]) / s, q[3] = 0.25 * s;
  }
  if (q[0] < 0)
    for (int k = 0; k < 4; k++)
      q[k] = -q[k];
}

/* <body ...> of hinge j's child: its place at q = 0 (pos = p + D0 a, quat(D0); the free
 * hinge's at the origin, its state sets it) */
static void body_open(FILE *fp, const fmb_model *m, int j, int ind) {
  double D0[9], p[3], a[3], pos[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0};
  fmb_model_hinge_frame(m, j, D0, p, a);
  if (fmb_model_hinge_type(m, j) != FMB_HINGE_FREE) {
    for (int r = 0; r < 3; r++)
      pos[r] = p[r] + D0[3 * r] * a[0] + D0[3 * r + 1] * a[1] + D0[3 * r + 2] * a[2];
    fmbi_mjcf_mat_to_quat(D0, q);
  }
  char w[32];
  fprintf(fp, "%*s<body name=\"", ind, "");
  fmbi_mjcf_put_name(fp, fmb_model_body_name(m, j));
  fprintf(fp, "\" pos=\"");
  fmbi_mjcf_put3(fp, pos);
  fprintf(fp, "\" quat=\"%s ", fmbi_mjcf_num(w, q[0]));
  fmbi_mjcf_put3(fp, q + 1);
  fprintf(fp, "\">\n");
}

/* The joint of hinge j: freejoint, or hinge / slide along the axis at the hinge point */
static void joint(FILE *fp, const fmb_model *m, int j, int ind) {
  fmb_hinge_type t = fmb_model_hinge_type(m, j);
  fprintf(fp, "%*s<%s name=\"", ind, "", t == FMB_HINGE_FREE ? "freejoint" : "joint");
  fmbi_mjcf_put_name(fp, fmb_model_hinge_name(m, j));
  if (t == FMB_HINGE_FREE) {
    fprintf(fp, "\"/>\n");
    return;
  }
  double a[3], axis[3], lo, hi;
  char c[32], l[32], u[32];
  fmb_model_hinge_frame(m, j, NULL, NULL, a);
  fmb_model_hinge_axis(m, j, axis);
  for (int k = 0; k < 3; k++)
    a[k] = 0.0 - a[k];
  fprintf(fp, "\" type=\"%s\" pos=\"", t == FMB_HINGE_PRISMATIC ? "slide" : "hinge");
  fmbi_mjcf_put3(fp, a);
  fprintf(fp, "\" axis=\"");
  fmbi_mjcf_put3(fp, axis);
  if (fmb_model_hinge_limits(m, j, &lo, &hi))
    fprintf(fp, "\" limited=\"true\" range=\"%s %s", fmbi_mjcf_num(l, lo), fmbi_mjcf_num(u, hi));
  else
    fprintf(fp, "\" limited=\"false");
  fprintf(fp, "\" damping=\"%s\" armature=\"0\" stiffness=\"0\" frictionloss=\"0\"/>\n",
          fmbi_mjcf_num(c, fmb_model_hinge_damping(m, j)));
}

/* <inertial>, then the body's geometry (mjcf_geoms.c) or, for a body without any, a box site
 * of its equivalent-inertia box (edges L_x^2 = 6 (I_yy + I_zz - I_xx) / m, ...) at the
 * centroid, so that a viewer shows something. Site, not geom: it has no mass and makes no
 * contact. */
static void inertial(FILE *fp, const fmb_model *m, int b, int ind) {
  double c[3], I[9], mass = fmb_model_body_mass(m, b), h[3], V[9], D[3], q[4];
  char w[32], ms[32];
  fmb_model_body_com(m, b, c);
  fmb_model_body_inertia(m, b, I);
  fmbi_sym3_eigen(I, V, D); /* the principal axes: columns of V, in the body frame */
  fmbi_mjcf_mat_to_quat(V, q);
  fprintf(fp, "%*s<inertial pos=\"", ind, "");
  fmbi_mjcf_put3(fp, c);
  fprintf(fp, "\" quat=\"%s ", fmbi_mjcf_num(w, q[0]));
  fmbi_mjcf_put3(fp, q + 1);
  fprintf(fp, "\" mass=\"%s\" diaginertia=\"", fmbi_mjcf_num(ms, mass));
  fmbi_mjcf_put3(fp, D);
  fprintf(fp, "\"/>\n");
  if (fmbi_mjcf_put_geoms(fp, m, b, ind) > 0)
    return;
  for (int k = 0; k < 3; k++) {
    double e2 = 6.0 * (I[0] + I[4] + I[8] - 2.0 * I[4 * k]) / mass;
    h[k] = fmax(0.5 * sqrt(fmax(e2, 0.0)), 0.01);
  }
  fprintf(fp, "%*s<site name=\"", ind, "");
  fmbi_mjcf_put_name(fp, fmb_model_body_name(m, b));
  fprintf(fp, "_box\" type=\"box\" pos=\"");
  fmbi_mjcf_put3(fp, c);
  fprintf(fp, "\" size=\"");
  fmbi_mjcf_put3(fp, h);
  fprintf(fp, "\" rgba=\"%s\"/>\n",
          fmb_model_body_nmodes(m, b) ? "0.3 0.5 0.9 0.6" : "0.7 0.7 0.7 1");
}

/* Body b (child of hinge b) and its subtree. */
static void emit_body(FILE *fp, const fmb_model *m, int b, int depth) {
  int ind = 2 * depth + 4, n = fmb_model_nbody(m);
  body_open(fp, m, b, ind);
  joint(fp, m, b, ind + 2);
  inertial(fp, m, b, ind + 2);
  for (int j = b + 1; j < n; j++) /* bodies are stored parents first */
    if (fmb_model_hinge_parent(m, j) == b)
      emit_body(fp, m, j, depth + 1);
  fprintf(fp, "%*s</body>\n", ind, "");
}

/* What MuJoCo cannot hold: a free hinge below another body, a body named "world". */
static fmb_status check_model(const fmb_model *m, fmb_error *err) {
  for (int j = 0; j < fmb_model_nbody(m); j++) {
    if (fmb_model_hinge_type(m, j) == FMB_HINGE_FREE && fmb_model_hinge_parent(m, j) >= 0)
      return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, fmb_model_hinge_name(m, j),
                        "free hinge on body %s: a MuJoCo free joint needs the world as parent",
                        fmb_model_body_name(m, fmb_model_hinge_parent(m, j)));
    if (!strcmp(fmb_model_body_name(m, j), "world"))
      return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "world",
                        "a body named 'world': MuJoCo keeps that name for its world body");
  }
  return FMB_OK;
}

static void write_mjcf(FILE *fp, const fmb_model *m, const fmb_mjcf_options *o) {
  char ts[32];
  fprintf(fp, "<mujoco model=\"");
  fmbi_mjcf_put_name(fp, fmb_model_name(m));
  fprintf(fp,
          "\">\n"
          "  <!-- written by flexmb %s: the rigid part of the model; flexible bodies as their\n"
          "       undeformed rigid equivalents -->\n"
          "  <compiler angle=\"radian\" inertiafromgeom=\"false\" boundmass=\"0\""
          " boundinertia=\"0\" balanceinertia=\"false\" fusestatic=\"false\"/>\n"
          "  <option timestep=\"%s\" gravity=\"0 0 0\" integrator=\"RK4\">\n"
          "    <flag contact=\"disable\"/>\n"
          "  </option>\n",
          FMB_VERSION_STRING, fmbi_mjcf_num(ts, o->timestep));
  fmbi_mjcf_put_assets(fp, m, o);
  fprintf(fp, "  <worldbody>\n");
  fmbi_mjcf_put_geoms(fp, m, -1, 4); /* the shapes on B0 */
  for (int j = 0; j < fmb_model_nbody(m); j++)
    if (fmb_model_hinge_parent(m, j) < 0)
      emit_body(fp, m, j, 0);
  fprintf(fp, "  </worldbody>\n</mujoco>\n");
}

static fmb_status check_options(const fmb_mjcf_options *o, fmb_error *err) {
  if (!(o->timestep > 0) || !isfinite(o->timestep))
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "timestep",
                      "the MJCF timestep must be finite and > 0, got %g", o->timestep);
  return FMB_OK;
}

char *fmb_mjcf_text(const fmb_model *m, const fmb_mjcf_options *opt, fmb_error *err) {
  fmb_mjcf_options def;
  if (!opt)
    fmb_mjcf_options_default(&def), opt = &def;
  if (check_options(opt, err) != FMB_OK || check_model(m, err) != FMB_OK)
    return NULL;
  char *text = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&text, &len);
  if (!fp) {
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory (the MJCF text)");
    return NULL;
  }
  write_mjcf(fp, m, opt);
  if (ferror(fp) | fclose(fp)) {
    free(text);
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory (the MJCF text)");
    return NULL;
  }
  return text;
}

fmb_status fmb_mjcf_write(const fmb_model *m, const char *path, const fmb_mjcf_options *opt,
                          fmb_error *err) {
  char *text = fmb_mjcf_text(m, opt, err);
  if (!text)
    return err->status;
  fmb_output out; /* beside path, renamed onto a regular file or nothing */
  fmb_status st = fmb_output_create(&out, path, "-o", err);
  if (st == FMB_OK) {
    fputs(text, out.fp);
    st = fmb_output_commit(&out, err);
  }
  free(text);
  return st;
}
