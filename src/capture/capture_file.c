/* Capture scenarios (docs/file_formats.md, "Capture scenarios"): the reader. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capture/capture_internal.h"
#include "engine/model_internal.h"
#include "io/scenario_read.h"
#include "io/yaml_read.h"
#include "util/bounds.h"
#include "util/suggest.h"
#include "util/vec3.h"

const fmb_model *fmb_capture_scenario_model(const fmb_capture_scenario *sc) {
  return sc->model;
}

int fmb_capture_scenario_warnings(const fmb_capture_scenario *sc, const fmb_error **warnings) {
  *warnings = sc->warnings;
  return sc->n_warnings;
}

void fmb_capture_scenario_free(fmb_capture_scenario *sc) {
  if (!sc)
    return;
  fmb_model_free(sc->model);
  fmb_model_spec_free(sc->spec);
  free(sc->state0);
  free(sc->warnings);
  free(sc);
}

/* ---------------------------------------------------------------------------------------
 * Loader
 * ------------------------------------------------------------------------------------- */

static const double pi = 3.14159265358979323846;

static const char *const top_keys[] = {"format",  "version",    "model",         "t_final",
                                       "dt",      "integrator", "output_every",  "initial",
                                       "gripper", "target",     "capture",       "geometry",
                                       "contact", "clearance",  "joint_control", NULL};

/* The bound of a value (util/bounds.h) and its unit, for messages. */
typedef struct bound {
  double max;
  const char *unit;
} bound;
static const bound LENGTH = {FMB_BOUND_LENGTH, "m"}, RATE = {FMB_BOUND_RATE, "m/s"},
                   RATE_DEG = {FMB_BOUND_RATE * 180 / 3.14159265358979323846, "deg/s"},
                   ANGLE_DEG = {FMB_BOUND_ANGLE * 180 / 3.14159265358979323846, "deg"},
                   GAIN = {FMB_BOUND_GAIN, ""}, TIME = {FMB_BOUND_TIME, "s"}, EXPONENT = {10, ""},
                   FRICTION = {100, ""};

/* A number (count 0) or a vector of count numbers within b; absent: an error if required,
 * else out is left as it is. */
static fmb_status get_values(const fmb_yaml *y, struct fy_node *map, const char *where,
                             const char *key, int required, int count, bound b, double *out) {
  int line;
  struct fy_node *n = fmb_yaml_get(map, key, &line);
  if (!n)
    return required ? fmb_yaml_fail(y, FMB_ERR_INPUT, fmb_yaml_line(map, 1), where,
                                    "missing required field '%s'", key)
                    : FMB_OK;
  fmb_status st = count ? fmb_yaml_vec(y, n, line, where, key, count, out)
                        : fmb_yaml_number(y, n, line, where, key, out);
  for (int k = 0; !st && k < (count ? count : 1); k++) {
    char f[FMB_NAME_MAX + 16];
    snprintf(f, sizeof f, count ? "%s[%d]" : "%s", key, k);
    st = fmb_yaml_bound(y, line, where, f, out[k], b.max, b.unit);
  }
  return st;
}

static fmb_status get_num(const fmb_yaml *y, struct fy_node *map, const char *where,
                          const char *key, int required, bound b, double *out) {
  return get_values(y, map, where, key, required, 0, b, out);
}

static fmb_status get_vec(const fmb_yaml *y, struct fy_node *map, const char *where,
                          const char *key, int required, bound b, double *out) {
  return get_values(y, map, where, key, required, 3, b, out);
}

/* A value of map (absent: left as it is) that must be >= 0 (positive: > 0) and within b. */
static fmb_status get_nonneg(const fmb_yaml *y, struct fy_node *map, const char *where,
                             const char *key, int required, int positive, bound b, double *out) {
  fmb_status st = get_num(y, map, where, key, required, b, out);
  int line;
  if (!st && fmb_yaml_get(map, key, &line) && (positive ? !(*out > 0) : !(*out >= 0)))
    st = fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be %s, got %.17g", key,
                       positive ? "> 0" : ">= 0", *out);
  return st;
}

/* The closest of the model's bodies to name, as " (did you mean 'B10'?)", or "". */
static const char *body_next(int i, void *m) {
  return i < fmb_model_nbody(m) ? fmb_model_body_name(m, i) : NULL;
}
static const char *coord_next(int i, void *m) {
  return i < fmb_model_ny(m) ? fmb_model_coord_name(m, i) : NULL;
}
static const char *body_hint(const fmb_model *m, const char *name, char *buf, size_t n) {
  const char *c = fmb_suggest(name, body_next, (void *)m);
  snprintf(buf, n, c ? " (did you mean '%s'?)" : "%s", c ? c : "");
  return buf;
}

static fmb_status get_str(const fmb_yaml *y, struct fy_node *map, const char *where,
                          const char *key, char *buf, size_t sz) {
  int line;
  struct fy_node *n;
  fmb_status st = fmb_yaml_require(y, map, fmb_yaml_line(map, 1), where, key, &n, &line);
  return st ? st : fmb_yaml_string(y, n, line, where, key, buf, sz);
}

/* The 9 numbers of a frame's rot must be a rotation: R R^T = E to 1e-9, det R = +1. */
static fmb_status check_rotation(const fmb_yaml *y, int line, const char *where, const char *key,
                                 const double R[9]) {
  double worst = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double g = R[3 * i] * R[3 * j] + R[3 * i + 1] * R[3 * j + 1] + R[3 * i + 2] * R[3 * j + 2];
      worst = fmax(worst, fabs(g - (i == j ? 1.0 : 0.0)));
    }
  double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
               R[2] * (R[3] * R[7] - R[4] * R[6]);
  if (!(worst <= 1e-9) || !(fabs(det - 1.0) < 1e-9))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where,
                         "%s must be a rotation matrix (orthonormal, det = +1), row-major; max "
                         "|R R^T - E| = %.3g, det = %.6g",
                         key, worst, det);
  return FMB_OK;
}

/* rot: E | P1 | P2 | [9 numbers, row-major] | {euler_deg: [a, b, g]} (x-y-z, eq. 29) */
static fmb_status get_rot(const fmb_yaml *y, struct fy_node *map, const char *where,
                          const char *key, double R[9]) {
  int line;
  m3_identity(R);
  struct fy_node *n = fmb_yaml_get(map, key, &line);
  if (!n)
    return FMB_OK;
  static const double P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0}, P2[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};
  if (fy_node_is_scalar(n)) {
    char b[8];
    fmb_status st = fmb_yaml_string(y, n, line, where, key, b, sizeof b);
    if (st)
      return st;
    if (!strcmp(b, "E"))
      return FMB_OK;
    if (!strcmp(b, "P1") || !strcmp(b, "P2")) {
      memcpy(R, b[1] == '1' ? P1 : P2, sizeof P1);
      return FMB_OK;
    }
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where,
                         "%s must be E, P1, P2, 9 numbers or {euler_deg: [...]}", key);
  }
  if (fy_node_is_sequence(n)) {
    fmb_status st = fmb_yaml_vec(y, n, line, where, key, 9, R);
    return st ? st : check_rotation(y, line, where, key, R);
  }
  static const char *const euler_keys[] = {"euler_deg", NULL};
  double e[3];
  struct fy_node *en = fy_node_is_mapping(n) ? fmb_yaml_get(n, "euler_deg", &line) : NULL;
  if (!en)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where,
                         "%s must be E, P1, P2, 9 numbers or {euler_deg: [...]}", key);
  fmb_status st = fmb_yaml_check_keys(y, n, line, where, euler_keys);
  if (!st)
    st = get_vec(y, n, where, "euler_deg", 1, ANGLE_DEG, e);
  if (st)
    return st;
  for (int k = 0; k < 3; k++)
    e[k] *= pi / 180;
  fmb_euler_xyz_to_matrix(e, R);
  return FMB_OK;
}

/* frame with z along u */
static void frame_z(const double u[3], double R[9]) {
  double z[3], x[3], yv[3], t[3] = {1, 0, 0};
  v3_copy(z, u);
  if (fabs(z[0]) > 0.8)
    v3_set(t, 0, 1, 0);
  v3_cross(x, t, z);
  v3_scale(x, x, 1.0 / sqrt(v3_dot(x, x)));
  v3_cross(yv, z, x);
  for (int i = 0; i < 3; i++) {
    R[3 * i] = x[i];
    R[3 * i + 1] = yv[i];
    R[3 * i + 2] = z[i];
  }
}

static const char *const shape_keys[] = {"name", "body",   "shape",      "pos",    "rot",
                                         "half", "radius", "top_radius", "length", "from",
                                         "to",   "points", NULL};

/* Entry item of geometry: into shape i (the entries before it may have made several). */
static fmb_status read_shape(const fmb_yaml *y, struct fy_node *n, int line,
                             fmb_capture_scenario *sc, int item, int i) {
  char where[48], kind[16];
  snprintf(where, sizeof where, "geometry[%d]", item);
  fmb_shape *s = &sc->shapes[i];
  memset(s, 0, sizeof *s);
  fmb_status st;
  if ((st = fmb_yaml_map(y, n, line, where, "a shape")) ||
      (st = fmb_yaml_check_keys(y, n, fmb_yaml_line(n, line), where, shape_keys)) ||
      (st = get_str(y, n, where, "name", s->name, sizeof s->name)) ||
      (st = get_str(y, n, where, "body", sc->shape_body[i], FMB_NAME_MAX)) ||
      (st = get_str(y, n, where, "shape", kind, sizeof kind)))
    return st;
  line = fmb_yaml_line(n, line);
  char hint[FMB_NAME_MAX + 32];
  if (fmb_capture_body_or_b0(sc->model, sc->shape_body[i]) < 0 && strcmp(sc->shape_body[i], "B0"))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "no body '%s' in the model%s",
                         sc->shape_body[i],
                         body_hint(sc->model, sc->shape_body[i], hint, sizeof hint));
  for (int k = 0; k < i; k++)
    if (!strcmp(sc->shapes[k].name, s->name))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "shape name '%s' is used twice", s->name);
  int kk = fmb_shape_kind_parse(kind);
  if (kk < 0) {
    static const char *const kinds[] = {"sphere", "box",  "capsule", "cylinder",
                                        "cone",   "hull", NULL};
    const char *c = fmb_suggest_list(kind, kinds);
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where,
                         "unknown shape '%s' (%s%s%ssphere, box, capsule, cylinder, cone, hull)",
                         kind, c ? "did you mean '" : "", c ? c : "", c ? "'? " : "");
  }
  s->kind = (fmb_shape_kind)kk;
  if ((st = get_vec(y, n, where, "pos", 0, LENGTH, s->pos)) ||
      (st = get_rot(y, n, where, "rot", s->R)))
    return st;
  int fl;
  struct fy_node *from = fmb_yaml_get(n, "from", &fl);
  switch (s->kind) {
  case FMB_SHAPE_SPHERE:
    st = get_num(y, n, where, "radius", 1, LENGTH, &s->radius);
    break;
  case FMB_SHAPE_BOX:
    st = get_vec(y, n, where, "half", 1, LENGTH, s->half);
    break;
  case FMB_SHAPE_CAPSULE:
  case FMB_SHAPE_CYLINDER:
  case FMB_SHAPE_CONE:
    if ((st = get_num(y, n, where, "radius", 1, LENGTH, &s->radius)))
      return st;
    if (s->kind == FMB_SHAPE_CONE &&
        (st = get_num(y, n, where, "top_radius", 0, LENGTH, &s->radius2)))
      return st;
    if (from) { /* axis from 'from' (cone: base) to 'to' (cone: top), body frame */
      double a[3], b[3], u[3];
      if ((st = get_vec(y, n, where, "from", 1, LENGTH, a)) ||
          (st = get_vec(y, n, where, "to", 1, LENGTH, b)))
        return st;
      v3_sub(u, b, a);
      double L = sqrt(v3_dot(u, u));
      if (!(L > 0))
        return fmb_yaml_fail(y, FMB_ERR_INPUT, fl, where, "'from' and 'to' coincide");
      v3_scale(u, u, 1.0 / L);
      frame_z(u, s->R);
      for (int k = 0; k < 3; k++)
        s->pos[k] = 0.5 * (a[k] + b[k]);
      s->half_length = 0.5 * L;
    } else {
      double L = 0;
      if ((st = get_num(y, n, where, "length", 1, LENGTH, &L)))
        return st;
      s->half_length = 0.5 * L;
    }
    break;
  case FMB_SHAPE_HULL: {
    int pl, cnt;
    struct fy_node *pts = fmb_yaml_get(n, "points", &pl);
    if (!pts)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "missing required field 'points'");
    if ((st = fmb_yaml_seq(y, pts, pl, where, "points", &cnt)))
      return st;
    if (cnt < 1 || cnt > FMB_HULL_MAX_POINTS)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, pl, where, "a hull needs 1 to %d points, got %d",
                           FMB_HULL_MAX_POINTS, cnt);
    s->n_points = cnt;
    for (int k = 0; k < cnt && !st; k++) {
      struct fy_node *pt = fmb_yaml_item(pts, k);
      int ptl = fmb_yaml_line(pt, pl);
      st = fmb_yaml_vec(y, pt, ptl, where, "points[]", 3, s->points[k]);
      for (int c = 0; !st && c < 3; c++)
        st = fmb_yaml_bound(y, ptl, where, "points[]", s->points[k][c], LENGTH.max, LENGTH.unit);
    }
    break;
  }
  }
  if (st)
    return st;
  fmb_error e2;
  if (fmb_shape_validate(s, &e2) != FMB_OK)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s: %s", s->name, e2.msg);
  return FMB_OK;
}

/* Shape names, then (with_bodies) the bodies that carry shapes, for "did you mean". */
typedef struct shape_names {
  const fmb_capture_scenario *sc;
  int with_bodies;
} shape_names;
static const char *shape_next(int i, void *user) {
  const shape_names *sn = user;
  int n = sn->sc->n_shapes;
  return i < n                          ? sn->sc->shapes[i].name
         : sn->with_bodies && i < 2 * n ? sn->sc->shape_body[i - n]
                                        : NULL;
}
static const char *shape_hint(const fmb_capture_scenario *sc, const char *name, int with_bodies,
                              char *buf, size_t n) {
  shape_names sn = {sc, with_bodies};
  const char *c = fmb_suggest(name, shape_next, &sn);
  snprintf(buf, n, c ? " (did you mean '%s'?)" : "%s", c ? c : "");
  return buf;
}

static int find_shape(const fmb_capture_scenario *sc, const char *name) {
  for (int i = 0; i < sc->n_shapes; i++)
    if (!strcmp(sc->shapes[i].name, name))
      return i;
  return -1;
}

/* A list of body or shape names into a shape set (marks[]). */
static fmb_status read_group(const fmb_yaml *y, struct fy_node *map, const char *key,
                             const fmb_capture_scenario *sc, char *marks) {
  int line, cnt;
  struct fy_node *n;
  fmb_status st = fmb_yaml_require(y, map, fmb_yaml_line(map, 1), "clearance", key, &n, &line);
  if (st || (st = fmb_yaml_seq(y, n, line, "clearance", key, &cnt)))
    return st;
  for (int i = 0; i < cnt; i++) {
    char nm[FMB_NAME_MAX], hint[FMB_NAME_MAX + 32];
    struct fy_node *item = fmb_yaml_item(n, i);
    int il = fmb_yaml_line(item, line);
    if ((st = fmb_yaml_string(y, item, il, "clearance", key, nm, sizeof nm)))
      return st;
    int hit = 0;
    for (int s = 0; s < sc->n_shapes; s++)
      if (!strcmp(sc->shapes[s].name, nm) || !strcmp(sc->shape_body[s], nm))
        marks[s] = 1, hit = 1;
    if (!hit)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, il, "clearance",
                           "'%s' names no shape and no body with a shape%s", nm,
                           shape_hint(sc, nm, 1, hint, sizeof hint));
  }
  return FMB_OK;
}

static fmb_status read_capture(const fmb_yaml *y, struct fy_node *root, fmb_capture_scenario *sc) {
  fmb_status st;
  struct fy_node *n, *t;
  int line;
  const fmb_model *m = sc->model;
  static const char *const gripper_keys[] = {"body", "pos", "rot", NULL};
  static const char *const target_keys[] = {
      "body", "grasp", "start", "velocity", "angular_velocity_deg", NULL};
  static const char *const grasp_keys[] = {"pos", "rot", NULL};
  static const char *const start_keys[] = {"offset", "euler_deg", NULL};
  static const char *const capture_keys[] = {"box", "max_angle_deg", NULL};
  /* gripper */
  if ((st = fmb_yaml_require(y, root, 1, "", "gripper", &n, &line)) ||
      (st = fmb_yaml_map(y, n, line, "", "gripper")) ||
      (st = fmb_yaml_check_keys(y, n, fmb_yaml_line(n, line), "gripper", gripper_keys)) ||
      (st = get_str(y, n, "gripper", "body", sc->gripper_body, FMB_NAME_MAX)) ||
      (st = get_vec(y, n, "gripper", "pos", 1, LENGTH, sc->grip_pos)) ||
      (st = get_rot(y, n, "gripper", "rot", sc->grip_R)))
    return st;
  char hint[FMB_NAME_MAX + 32];
  int bl = line;
  fmb_yaml_get(n, "body", &bl);
  if (fmb_model_find_body(m, sc->gripper_body) < 0)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, bl, "gripper", "no body '%s'%s", sc->gripper_body,
                         body_hint(m, sc->gripper_body, hint, sizeof hint));
  /* target */
  if ((st = fmb_yaml_require(y, root, 1, "", "target", &t, &line)) ||
      (st = fmb_yaml_map(y, t, line, "", "target")) ||
      (st = fmb_yaml_check_keys(y, t, fmb_yaml_line(t, line), "target", target_keys)) ||
      (st = get_str(y, t, "target", "body", sc->target_body, FMB_NAME_MAX)))
    return st;
  int tb = fmb_model_find_body(m, sc->target_body);
  bl = line;
  fmb_yaml_get(t, "body", &bl);
  if (tb < 0 || fmb_model_hinge_type(m, tb) != FMB_HINGE_FREE)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, bl, "target",
                         "target body '%s' must be a body on a free hinge%s", sc->target_body,
                         tb < 0 ? body_hint(m, sc->target_body, hint, sizeof hint) : "");
  struct fy_node *g;
  int gl;
  if ((st = fmb_yaml_require(y, t, line, "target", "grasp", &g, &gl)) ||
      (st = fmb_yaml_map(y, g, gl, "target", "grasp")) ||
      (st = fmb_yaml_check_keys(y, g, fmb_yaml_line(g, gl), "target.grasp", grasp_keys)) ||
      (st = get_vec(y, g, "target.grasp", "pos", 1, LENGTH, sc->grasp_pos)) ||
      (st = get_rot(y, g, "target.grasp", "rot", sc->grasp_R)))
    return st;
  /* initial target pose from the grasp frame's offset in the gripper frame */
  double off[3] = {0, 0, 0}, eul[3] = {0, 0, 0}, vel[3] = {0, 0, 0}, w[3] = {0, 0, 0};
  struct fy_node *s0 = fmb_yaml_get(t, "start", &gl);
  if (s0 && ((st = fmb_yaml_map(y, s0, gl, "target", "start")) ||
             (st = fmb_yaml_check_keys(y, s0, fmb_yaml_line(s0, gl), "target.start", start_keys)) ||
             (st = get_vec(y, s0, "target.start", "offset", 1, LENGTH, off)) ||
             (st = get_vec(y, s0, "target.start", "euler_deg", 0, ANGLE_DEG, eul))))
    return st;
  if ((st = get_vec(y, t, "target", "velocity", 0, RATE, vel)) ||
      (st = get_vec(y, t, "target", "angular_velocity_deg", 0, RATE_DEG, w)))
    return st;
  {
    fmb_data *d = fmb_data_create(m, &sc->options, y->err);
    if (!d)
      return y->err->status;
    memcpy(fmb_data_state(d), sc->state0, sizeof(double) * (size_t)m->nstate);
    fmb_outputs o;
    st = fmb_outputs_eval(m, d, &o, y->err);
    if (!st) {
      double rb[3], Ab[9], rG[3], AG[9], rN[3], AN[9], AT[9], rT[3], Re[9], tmp[3];
      fmb_data_body_pose(d, fmb_model_find_body(m, sc->gripper_body), rb, Ab);
      m3_mul(AG, Ab, sc->grip_R);
      m3_mulv(tmp, Ab, sc->grip_pos);
      v3_add(rG, rb, tmp);
      m3_mulv(tmp, AG, off);
      v3_add(rN, rG, tmp);
      for (int k = 0; k < 3; k++)
        eul[k] *= pi / 180, w[k] *= pi / 180;
      fmb_euler_xyz_to_matrix(eul, Re);
      m3_mul(AN, AG, Re);
      m3_mul_bt(AT, AN, sc->grasp_R);
      m3_mulv(tmp, AT, sc->grasp_pos);
      v3_sub(rT, rN, tmp);
      double vT[3], wT[3];
      m3_mulv(vT, AN, vel); /* velocity in the grasp frame's axes at t = 0 */
      m3_mulv(wT, AT, w);   /* angular velocity in the target frame */
      fmb_state_set_free_hinge(m, sc->state0, tb, rT, AT, vT, wT, NULL);
    }
    fmb_data_free(d);
    if (st)
      return st;
  }
  /* capture box */
  if ((st = fmb_yaml_require(y, root, 1, "", "capture", &n, &line)) ||
      (st = fmb_yaml_map(y, n, line, "", "capture")) ||
      (st = fmb_yaml_check_keys(y, n, fmb_yaml_line(n, line), "capture", capture_keys)) ||
      (st = get_vec(y, n, "capture", "box", 1, LENGTH, sc->box)))
    return st;
  int al = line;
  fmb_yaml_get(n, "box", &al);
  for (int k = 0; k < 3; k++)
    if (!(sc->box[k] > 0))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, al, "capture", "box half extents must be > 0");
  sc->max_angle = 10;
  if ((st = get_num(y, n, "capture", "max_angle_deg", 0, ANGLE_DEG, &sc->max_angle)))
    return st;
  if (fmb_yaml_get(n, "max_angle_deg", &al) && !(sc->max_angle > 0 && sc->max_angle <= 180))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, al, "capture",
                         "max_angle_deg must be in (0, 180] (the largest angle between the "
                         "gripper and grasp frames at capture), got %.17g",
                         sc->max_angle);
  sc->max_angle *= pi / 180;
  return FMB_OK;
}

/* Contact pair i, the sequence pr at line prl: two shapes on two bodies, not listed before. */
static fmb_status read_pair(const fmb_yaml *y, struct fy_node *pr, int prl, int i,
                            fmb_capture_scenario *sc) {
  int n2;
  fmb_status st = fmb_yaml_seq(y, pr, prl, "contact", "pairs[]", &n2);
  if (st)
    return st;
  if (n2 != 2)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, prl, "contact", "a pair names two shapes");
  char nm[2][FMB_NAME_MAX], hint[FMB_NAME_MAX + 32];
  int *pair = sc->pair[i];
  for (int k = 0; k < 2; k++) {
    if ((st = fmb_yaml_string(y, fmb_yaml_item(pr, k), prl, "contact", "pairs[]", nm[k],
                              sizeof nm[k])))
      return st;
    if ((pair[k] = find_shape(sc, nm[k])) < 0)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, prl, "contact", "no shape '%s' in geometry%s", nm[k],
                           shape_hint(sc, nm[k], 0, hint, sizeof hint));
  }
  if (pair[0] == pair[1])
    return fmb_yaml_fail(y, FMB_ERR_INPUT, prl, "contact",
                         "the pair [%s, %s] names one shape twice: a contact pair is two shapes",
                         nm[0], nm[1]);
  if (!strcmp(sc->shape_body[pair[0]], sc->shape_body[pair[1]]))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, prl, "contact",
                         "the pair [%s, %s]: both shapes are on body %s, which cannot touch "
                         "itself",
                         nm[0], nm[1], sc->shape_body[pair[0]]);
  for (int j = 0; j < i; j++)
    if ((sc->pair[j][0] == pair[0] && sc->pair[j][1] == pair[1]) ||
        (sc->pair[j][0] == pair[1] && sc->pair[j][1] == pair[0]))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, prl, "contact", "the pair [%s, %s] is listed twice",
                           nm[0], nm[1]);
  return FMB_OK;
}

/* contact.pairs (optional). */
static fmb_status read_pairs(const fmb_yaml *y, struct fy_node *c, fmb_capture_scenario *sc) {
  int pl, cnt;
  struct fy_node *pairs = fmb_yaml_get(c, "pairs", &pl);
  if (!pairs)
    return FMB_OK;
  fmb_status st = fmb_yaml_seq(y, pairs, pl, "contact", "pairs", &cnt);
  if (st)
    return st;
  if (cnt > CAP_MAX_PAIRS)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, pl, "contact", "at most %d pairs", CAP_MAX_PAIRS);
  for (int i = 0; i < cnt; i++) {
    struct fy_node *pr = fmb_yaml_item(pairs, i);
    if ((st = read_pair(y, pr, fmb_yaml_line(pr, pl), i, sc)))
      return st;
  }
  sc->n_pairs = cnt;
  return FMB_OK;
}

/* The contact law and the collision method of contact: (a mapping at line). */
static fmb_status read_law(const fmb_yaml *y, struct fy_node *c, int line,
                           fmb_capture_scenario *sc) {
  char law[32] = "hunt_crossley", meth[16] = "mpr";
  int pl;
  fmb_status st;
  struct fy_node *ln = fmb_yaml_get(c, "law", &pl);
  if (ln && (st = fmb_yaml_string(y, ln, pl, "contact", "law", law, sizeof law)))
    return st;
  if (!strcmp(law, "spring_damper"))
    sc->law.kind = FMB_CONTACT_SPRING_DAMPER, sc->law.exponent = 1;
  else if (strcmp(law, "hunt_crossley"))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, pl, "contact",
                         "law must be hunt_crossley or spring_damper, got '%s'", law);
  ln = fmb_yaml_get(c, "method", &pl);
  if (ln && (st = fmb_yaml_string(y, ln, pl, "contact", "method", meth, sizeof meth)))
    return st;
  if (!strcmp(meth, "gjk_epa"))
    sc->ccd.method = FMB_CCD_GJK_EPA;
  else if (strcmp(meth, "mpr"))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, pl, "contact", "method must be mpr or gjk_epa");
  if ((st = get_num(y, c, "contact", "stiffness", 0, GAIN, &sc->law.stiffness)) ||
      (st = get_num(y, c, "contact", "exponent", 0, EXPONENT, &sc->law.exponent)) ||
      (st = get_num(y, c, "contact", "damping", 0, GAIN, &sc->law.damping)) ||
      (st = get_num(y, c, "contact", "friction", 0, FRICTION, &sc->law.friction)) ||
      (st = get_num(y, c, "contact", "slip_velocity", 0, RATE, &sc->law.slip_velocity)))
    return st;
  fmb_error e2;
  if (fmb_contact_law_validate(&sc->law, &e2))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "contact", "%s", e2.msg);
  return FMB_OK;
}

/* clearance: (a mapping at line): the pairs of shapes of a and b monitored. */
static fmb_status read_clearance(const fmb_yaml *y, struct fy_node *cl, int line,
                                 fmb_capture_scenario *sc) {
  static const char *const clear_keys[] = {"a", "b", "warn_distance", NULL};
  char ma[CAP_MAX_SHAPES] = {0}, mb[CAP_MAX_SHAPES] = {0};
  fmb_status st;
  if ((st = fmb_yaml_map(y, cl, line, "", "clearance")) ||
      (st = fmb_yaml_check_keys(y, cl, fmb_yaml_line(cl, line), "clearance", clear_keys)) ||
      (st = read_group(y, cl, "a", sc, ma)) || (st = read_group(y, cl, "b", sc, mb)) ||
      (st = get_nonneg(y, cl, "clearance", "warn_distance", 0, 0, LENGTH, &sc->warn_distance)))
    return st;
  for (int i = 0; i < sc->n_shapes; i++)
    for (int j = 0; j < sc->n_shapes; j++)
      if (ma[i] && mb[j] && i != j) {
        if (sc->n_clear == CAP_MAX_CLEAR) /* refused, never cut short */
          return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "clearance",
                               "the groups a and b make more than %d pairs of shapes to "
                               "monitor: name fewer shapes",
                               CAP_MAX_CLEAR);
        sc->clear[sc->n_clear][0] = i;
        sc->clear[sc->n_clear][1] = j;
        sc->n_clear++;
      }
  return FMB_OK;
}

static fmb_status read_contact(const fmb_yaml *y, struct fy_node *root, fmb_capture_scenario *sc) {
  static const char *const keys[] = {"pairs",         "law",     "stiffness",
                                     "exponent",      "damping", "friction",
                                     "slip_velocity", "method",  NULL};
  int line;
  fmb_status st;
  fmb_contact_law_default(&sc->law);
  fmb_ccd_options_default(&sc->ccd);
  struct fy_node *c = fmb_yaml_get(root, "contact", &line);
  if (c && ((st = fmb_yaml_map(y, c, line, "", "contact")) ||
            (st = fmb_yaml_check_keys(y, c, fmb_yaml_line(c, line), "contact", keys)) ||
            (st = read_pairs(y, c, sc)) || (st = read_law(y, c, line, sc))))
    return st;
  struct fy_node *cl = fmb_yaml_get(root, "clearance", &line);
  return cl ? read_clearance(y, cl, line, sc) : FMB_OK;
}

/* t_final > 0, 0 < dt <= t_final, output_every a whole number >= 1 (default 1), each
 * refused at its own line. */
static fmb_status read_time_grid(const fmb_yaml *y, struct fy_node *root,
                                 fmb_capture_scenario *sc) {
  int tl = 1, dl = 1, el;
  fmb_status st;
  if ((st = get_nonneg(y, root, "", "t_final", 1, 1, TIME, &sc->t_final)) ||
      (st = get_nonneg(y, root, "", "dt", 1, 1, TIME, &sc->dt)))
    return st;
  fmb_yaml_get(root, "t_final", &tl);
  fmb_yaml_get(root, "dt", &dl);
  if (sc->dt > sc->t_final)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, dl, "", "dt (%.17g) must not exceed t_final (%.17g)",
                         sc->dt, sc->t_final);
  sc->output_every = 1;
  struct fy_node *n = fmb_yaml_get(root, "output_every", &el);
  long k;
  if (n && (st = fmb_yaml_int(y, n, el, "", "output_every", &k)))
    return st;
  if (n && k < 1)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, el, "", "output_every must be >= 1, got %ld", k);
  if (n)
    sc->output_every = (int)k;
  return FMB_OK;
}

/* joint control: tau = -kp (q - q0) - kd dq about the initial angles of revolute
 * coordinates, each named once; kp, kd >= 0. */
static fmb_status read_joint_control(const fmb_yaml *y, struct fy_node *n, int line,
                                     fmb_capture_scenario *sc) {
  static const char *const keys[] = {"coords", "kp", "kd", NULL};
  const fmb_model *m = sc->model;
  int cl, cnt;
  struct fy_node *cs;
  fmb_status st;
  if ((st = fmb_yaml_map(y, n, line, "", "joint_control")) ||
      (st = fmb_yaml_check_keys(y, n, fmb_yaml_line(n, line), "joint_control", keys)) ||
      (st = fmb_yaml_require(y, n, line, "joint_control", "coords", &cs, &cl)) ||
      (st = fmb_yaml_seq(y, cs, cl, "joint_control", "coords", &cnt)) ||
      (st = get_nonneg(y, n, "joint_control", "kp", 1, 0, GAIN, &sc->kp)) ||
      (st = get_nonneg(y, n, "joint_control", "kd", 1, 0, GAIN, &sc->kd)))
    return st;
  if (cnt > CAP_MAX_CTRL)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, cl, "joint_control", "at most %d coordinates, found %d",
                         CAP_MAX_CTRL, cnt);
  for (int i = 0; i < cnt; i++) {
    struct fy_node *item = fmb_yaml_item(cs, i);
    int il = fmb_yaml_line(item, cl);
    if ((st = fmb_yaml_string(y, item, il, "joint_control", "coords", sc->ctrl_name[i],
                              FMB_NAME_MAX)))
      return st;
    int iy = fmb_model_find_coord(m, sc->ctrl_name[i]);
    int h = iy >= 0 ? fmb_model_find_hinge(m, sc->ctrl_name[i]) : -1;
    if (h < 0 || fmb_model_hinge_type(m, h) != FMB_HINGE_REVOLUTE ||
        fmb_model_hinge_yoff(m, h) != iy) {
      const char *c = iy < 0 ? fmb_suggest(sc->ctrl_name[i], coord_next, (void *)m) : NULL;
      return fmb_yaml_fail(y, FMB_ERR_INPUT, il, "joint_control",
                           "'%s' is not the coordinate of a revolute hinge%s%s%s", sc->ctrl_name[i],
                           c ? " (did you mean '" : "", c ? c : "", c ? "'?)" : "");
    }
    for (int k = 0; k < i; k++)
      if (!strcmp(sc->ctrl_name[k], sc->ctrl_name[i]))
        return fmb_yaml_fail(y, FMB_ERR_INPUT, il, "joint_control", "'%s' is listed twice",
                             sc->ctrl_name[i]);
    sc->ctrl_ref[i] = sc->state0[fmb_model_coord_qidx(sc->model, iy)];
  }
  sc->n_ctrl = cnt;
  return FMB_OK;
}

static fmb_status read_file(const fmb_yaml *y, struct fy_node *root, void *obj) {
  fmb_capture_scenario *sc = obj;
  fmb_status st;
  struct fy_node *n;
  int line;
  snprintf(sc->file, sizeof sc->file, "%s", y->file);
  if ((st = fmb_yaml_check_keys(y, root, 1, "", top_keys)) ||
      (st = fmb_yaml_header(y, root, "flexmb-capture")))
    return st;
  if ((st = fmb_scenario_model_path(y, root, sc->model_file, sizeof sc->model_file, &line)))
    return st;
  if (!(sc->spec = fmb_model_spec_load(sc->model_file, y->err)) ||
      !(sc->model = fmb_model_compile(sc->spec, y->err)))
    return y->err->status;
  const fmb_model *m = sc->model;
  if ((st = read_time_grid(y, root, sc)))
    return st;
  sc->method = FMB_METHOD_GILL;
  if ((n = fmb_yaml_get(root, "integrator", &line))) {
    char b[16];
    if ((st = fmb_yaml_string(y, n, line, "", "integrator", b, sizeof b)))
      return st;
    if (!strcmp(b, "rk4"))
      sc->method = FMB_METHOD_RK4;
    else if (strcmp(b, "gill"))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "", "integrator must be gill or rk4");
  }
  fmb_options_default(&sc->options);
  sc->state0 = calloc((size_t)m->nstate, sizeof(double));
  if (!sc->state0)
    return fmb_yaml_fail(y, FMB_ERR_NOMEM, 0, "", "out of memory");
  if ((n = fmb_yaml_get(root, "initial", &line)) &&
      (st = fmb_scenario_read_initial(y, m, n, line, sc->state0, &sc->warnings, &sc->n_warnings)))
    return st;
  if (!n) /* the zero configuration: a quaternion hinge at the identity */
    fmb_state_normalize_quats(m, sc->state0);
  if ((n = fmb_yaml_get(root, "joint_control", &line)) && (st = read_joint_control(y, n, line, sc)))
    return st;
  if ((n = fmb_yaml_get(root, "geometry", &line))) {
    int cnt;
    if ((st = fmb_yaml_seq(y, n, line, "", "geometry", &cnt)))
      return st;
    if (cnt > CAP_MAX_SHAPES)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "", "at most %d shapes", CAP_MAX_SHAPES);
    for (int i = 0; i < cnt; i++) {
      struct fy_node *item = fmb_yaml_item(n, i);
      int fl;
      char where[48];
      snprintf(where, sizeof where, "geometry[%d]", i);
      if (fy_node_is_mapping(item) && fmb_yaml_get(item, "from_model", &fl))
        st = fmb_capture_model_shapes(y, item, line, where, sc); /* capture_model_shapes.c */
      else if (sc->n_shapes == CAP_MAX_SHAPES)
        st = fmb_yaml_fail(y, FMB_ERR_INPUT, line, "", "at most %d shapes", CAP_MAX_SHAPES);
      else if (!(st = read_shape(y, item, line, sc, i, sc->n_shapes)))
        sc->n_shapes++;
      if (st)
        return st;
    }
  }
  if ((st = read_capture(y, root, sc)))
    return st;
  return read_contact(y, root, sc);
}

static void capture_scenario_destroy(void *sc) {
  fmb_capture_scenario_free(sc);
}

fmb_capture_scenario *fmb_capture_scenario_load(const char *path, fmb_error *err) {
  return fmb_yaml_load(path, err, "capture scenario", sizeof(fmb_capture_scenario), read_file,
                       capture_scenario_destroy);
}
