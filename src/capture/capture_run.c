/* Capture scenarios (docs/file_formats.md, "Capture scenarios") and the capture run:
 * the pre-impact scene under joint control with contact forces between the gripper and the
 * target's grasp feature, the capture event when the gripper frame enters the capture box of
 * the grasp (nozzle) frame, the switch to the compounded system (src/capture.c), and the
 * post-impact motion, written as one CSV. A clearance monitor follows the least distance
 * between two groups of bodies (arm links and target wings) along the run.
 *
 * Everything is allocated at setup, except at the capture event itself: the post-impact
 * model is compiled there, once, because its weld comes from the relative pose at capture. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/number_format.h"
#include "flexmb/capture.h"
#include "engine/model_internal.h"
#include "util/errors.h"
#include "util/clock.h"
#include "io/csv.h"
#include "run/columns.h"
#include "run/run_options.h"
#include "io/scenario_read.h"
#include "util/vec3.h"
#include "io/yaml_read.h"

#define CAP_MAX_CTRL 64
#define CAP_MAX_SHAPES 64
#define CAP_MAX_PAIRS 16
#define CAP_MAX_CLEAR 256

struct fmb_capture_scenario {
  char file[FMB_PATH_MAX];
  char model_file[FMB_PATH_MAX];
  fmb_model_spec *spec;
  fmb_model *model;
  double t_final, dt;
  int output_every;
  fmb_method method;
  fmb_options options;
  double *state0;
  int n_ctrl;
  char ctrl_name[CAP_MAX_CTRL][FMB_NAME_MAX];
  double ctrl_ref[CAP_MAX_CTRL];
  double kp, kd;
  char target_body[FMB_NAME_MAX], gripper_body[FMB_NAME_MAX];
  double grip_pos[3], grip_R[9];   /* gripper frame in the gripper body's frame */
  double grasp_pos[3], grasp_R[9]; /* grasp frame in the target body's frame */
  double box[3], max_angle;
  int n_shapes;
  fmb_shape shapes[CAP_MAX_SHAPES];
  char shape_body[CAP_MAX_SHAPES][FMB_NAME_MAX];
  int n_pairs;
  int pair[CAP_MAX_PAIRS][2];
  fmb_contact_law law;
  fmb_ccd_options ccd;
  int n_clear;
  int clear[CAP_MAX_CLEAR][2];
  double warn_distance;
};

const fmb_model *fmb_capture_scenario_model(const fmb_capture_scenario *sc) {
  return sc->model;
}

void fmb_capture_scenario_free(fmb_capture_scenario *sc) {
  if (!sc)
    return;
  fmb_model_free(sc->model);
  fmb_model_spec_free(sc->spec);
  free(sc->state0);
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

/* A number (count 0) or a vector of count numbers; absent: an error if required, else out
 * is left as it is. */
static fmb_status get_values(const fmb_yaml *y, struct fy_node *map, const char *where,
                             const char *key, int required, int count, double *out) {
  int line;
  struct fy_node *n = fmb_yaml_get(map, key, &line);
  if (!n)
    return required ? fmb_yaml_fail(y, FMB_ERR_INPUT, fmb_yaml_line(map, 1), where,
                                    "missing required field '%s'", key)
                    : FMB_OK;
  return count ? fmb_yaml_vec(y, n, line, where, key, count, out)
               : fmb_yaml_number(y, n, line, where, key, out);
}

static fmb_status get_num(const fmb_yaml *y, struct fy_node *map, const char *where,
                          const char *key, int required, double *out) {
  return get_values(y, map, where, key, required, 0, out);
}

static fmb_status get_vec(const fmb_yaml *y, struct fy_node *map, const char *where,
                          const char *key, int required, double *out) {
  return get_values(y, map, where, key, required, 3, out);
}

static fmb_status get_str(const fmb_yaml *y, struct fy_node *map, const char *where,
                          const char *key, char *buf, size_t sz) {
  int line;
  struct fy_node *n;
  fmb_status st = fmb_yaml_require(y, map, fmb_yaml_line(map, 1), where, key, &n, &line);
  return st ? st : fmb_yaml_string(y, n, line, where, key, buf, sz);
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
  if (fy_node_is_sequence(n))
    return fmb_yaml_vec(y, n, line, where, key, 9, R);
  double e[3];
  struct fy_node *en = fmb_yaml_get(n, "euler_deg", &line);
  if (!en)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where,
                         "%s must be E, P1, P2, 9 numbers or {euler_deg: [...]}", key);
  fmb_status st = fmb_yaml_vec(y, en, line, where, "euler_deg", 3, e);
  if (st)
    return st;
  for (int k = 0; k < 3; k++)
    e[k] *= pi / 180;
  fmb_euler_xyz_to_matrix(e, R);
  return FMB_OK;
}

static int body_or_b0(const fmb_model *m, const char *name) {
  return strcmp(name, "B0") ? fmb_model_find_body(m, name) : -1;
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

static fmb_status read_shape(const fmb_yaml *y, struct fy_node *n, int line,
                             fmb_capture_scenario *sc, int i) {
  char where[48], kind[16];
  snprintf(where, sizeof where, "geometry[%d]", i);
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
  if (body_or_b0(sc->model, sc->shape_body[i]) < 0 && strcmp(sc->shape_body[i], "B0"))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "no body '%s' in the model",
                         sc->shape_body[i]);
  for (int k = 0; k < i; k++)
    if (!strcmp(sc->shapes[k].name, s->name))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "shape name '%s' is used twice", s->name);
  int kk = fmb_shape_kind_parse(kind);
  if (kk < 0)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where,
                         "unknown shape '%s' (sphere, box, capsule, cylinder, cone, hull)", kind);
  s->kind = (fmb_shape_kind)kk;
  if ((st = get_vec(y, n, where, "pos", 0, s->pos)) || (st = get_rot(y, n, where, "rot", s->R)))
    return st;
  int fl;
  struct fy_node *from = fmb_yaml_get(n, "from", &fl);
  switch (s->kind) {
  case FMB_SHAPE_SPHERE:
    st = get_num(y, n, where, "radius", 1, &s->radius);
    break;
  case FMB_SHAPE_BOX:
    st = get_vec(y, n, where, "half", 1, s->half);
    break;
  case FMB_SHAPE_CAPSULE:
  case FMB_SHAPE_CYLINDER:
  case FMB_SHAPE_CONE:
    if ((st = get_num(y, n, where, "radius", 1, &s->radius)))
      return st;
    if (s->kind == FMB_SHAPE_CONE && (st = get_num(y, n, where, "top_radius", 0, &s->radius2)))
      return st;
    if (from) { /* axis from 'from' (cone: base) to 'to' (cone: top), body frame */
      double a[3], b[3], u[3];
      if ((st = get_vec(y, n, where, "from", 1, a)) || (st = get_vec(y, n, where, "to", 1, b)))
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
      if ((st = get_num(y, n, where, "length", 1, &L)))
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
    for (int k = 0; k < cnt && !st; k++)
      st = fmb_yaml_vec(y, fmb_yaml_item(pts, k), pl, where, "points[]", 3, s->points[k]);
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
    char nm[FMB_NAME_MAX];
    if ((st = fmb_yaml_string(y, fmb_yaml_item(n, i), line, "clearance", key, nm, sizeof nm)))
      return st;
    int hit = 0;
    for (int s = 0; s < sc->n_shapes; s++)
      if (!strcmp(sc->shapes[s].name, nm) || !strcmp(sc->shape_body[s], nm))
        marks[s] = 1, hit = 1;
    if (!hit)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "clearance",
                           "'%s' names no shape and no body with a shape", nm);
  }
  return FMB_OK;
}

static fmb_status read_initial(const fmb_yaml *y, struct fy_node *map, int line,
                               fmb_capture_scenario *sc) {
  const fmb_model *m = sc->model;
  int ny = fmb_model_ny(m);
  fmb_status st = fmb_yaml_map(y, map, line, "", "initial");
  void *it = NULL;
  struct fy_node_pair *p;
  while (!st && (p = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(p), *v = fy_node_pair_value(p);
    int kline = fmb_yaml_line(k, line);
    char key[FMB_NAME_MAX + 8], name[FMB_NAME_MAX + 8];
    if ((st = fmb_yaml_string(y, k, kline, "initial", "key", key, sizeof key)))
      break;
    int rate, deg, iy = fmb_scenario_initial_coord(m, key, name, sizeof name, &rate, &deg);
    if (iy < 0)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, kline, "initial",
                           "unknown coordinate or rate '%s' of model %s", name, fmb_model_name(m));
    double val;
    if ((st = fmb_yaml_number(y, v, kline, "initial", key, &val)))
      break;
    sc->state0[rate * ny + iy] = deg ? val * pi / 180 : val;
  }
  return st;
}

static fmb_status read_capture(const fmb_yaml *y, struct fy_node *root, fmb_capture_scenario *sc) {
  fmb_status st;
  struct fy_node *n, *t;
  int line;
  const fmb_model *m = sc->model;
  /* gripper */
  if ((st = fmb_yaml_require(y, root, 1, "", "gripper", &n, &line)) ||
      (st = fmb_yaml_map(y, n, line, "", "gripper")) ||
      (st = get_str(y, n, "gripper", "body", sc->gripper_body, FMB_NAME_MAX)) ||
      (st = get_vec(y, n, "gripper", "pos", 1, sc->grip_pos)) ||
      (st = get_rot(y, n, "gripper", "rot", sc->grip_R)))
    return st;
  if (fmb_model_find_body(m, sc->gripper_body) < 0)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "gripper", "no body '%s'", sc->gripper_body);
  /* target */
  if ((st = fmb_yaml_require(y, root, 1, "", "target", &t, &line)) ||
      (st = fmb_yaml_map(y, t, line, "", "target")) ||
      (st = get_str(y, t, "target", "body", sc->target_body, FMB_NAME_MAX)))
    return st;
  int tb = fmb_model_find_body(m, sc->target_body);
  if (tb < 0 || fmb_model_hinge_type(m, tb) != FMB_HINGE_FREE)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "target",
                         "target body '%s' must be a body on a free hinge", sc->target_body);
  struct fy_node *g;
  int gl;
  if ((st = fmb_yaml_require(y, t, line, "target", "grasp", &g, &gl)) ||
      (st = get_vec(y, g, "target.grasp", "pos", 1, sc->grasp_pos)) ||
      (st = get_rot(y, g, "target.grasp", "rot", sc->grasp_R)))
    return st;
  /* initial target pose from the grasp frame's offset in the gripper frame */
  double off[3] = {0, 0, 0}, eul[3] = {0, 0, 0}, vel[3] = {0, 0, 0}, w[3] = {0, 0, 0};
  struct fy_node *s0 = fmb_yaml_get(t, "start", &gl);
  if (s0 && ((st = get_vec(y, s0, "target.start", "offset", 1, off)) ||
             (st = get_vec(y, s0, "target.start", "euler_deg", 0, eul))))
    return st;
  if ((st = get_vec(y, t, "target", "velocity", 0, vel)) ||
      (st = get_vec(y, t, "target", "angular_velocity_deg", 0, w)))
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
      double vT[3], wT[3], q[6], qd[6];
      m3_mulv(vT, AN, vel); /* velocity in the grasp frame's axes at t = 0 */
      m3_mulv(wT, AT, w);   /* angular velocity in the target frame */
      fmb_frame_to_free_hinge_coords(rT, AT, vT, wT, NULL, q, qd);
      int it = m->hinge[tb].yoff;
      for (int k = 0; k < 6; k++) {
        sc->state0[it + k] = q[k];
        sc->state0[m->ny + it + k] = qd[k];
      }
    }
    fmb_data_free(d);
    if (st)
      return st;
  }
  /* capture box */
  if ((st = fmb_yaml_require(y, root, 1, "", "capture", &n, &line)) ||
      (st = get_vec(y, n, "capture", "box", 1, sc->box)))
    return st;
  sc->max_angle = 10;
  if ((st = get_num(y, n, "capture", "max_angle_deg", 0, &sc->max_angle)))
    return st;
  sc->max_angle *= pi / 180;
  for (int k = 0; k < 3; k++)
    if (!(sc->box[k] > 0))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "capture", "box half extents must be > 0");
  return FMB_OK;
}

static fmb_status read_contact(const fmb_yaml *y, struct fy_node *root, fmb_capture_scenario *sc) {
  int line;
  fmb_status st;
  fmb_contact_law_default(&sc->law);
  fmb_ccd_options_default(&sc->ccd);
  struct fy_node *c = fmb_yaml_get(root, "contact", &line);
  if (c) {
    static const char *const keys[] = {"pairs",         "law",     "stiffness",
                                       "exponent",      "damping", "friction",
                                       "slip_velocity", "method",  NULL};
    if ((st = fmb_yaml_map(y, c, line, "", "contact")) ||
        (st = fmb_yaml_check_keys(y, c, fmb_yaml_line(c, line), "contact", keys)))
      return st;
    int pl, cnt;
    struct fy_node *pairs = fmb_yaml_get(c, "pairs", &pl);
    if (pairs) {
      if ((st = fmb_yaml_seq(y, pairs, pl, "contact", "pairs", &cnt)))
        return st;
      if (cnt > CAP_MAX_PAIRS)
        return fmb_yaml_fail(y, FMB_ERR_INPUT, pl, "contact", "at most %d pairs", CAP_MAX_PAIRS);
      for (int i = 0; i < cnt; i++) {
        struct fy_node *pr = fmb_yaml_item(pairs, i);
        int n2;
        if ((st = fmb_yaml_seq(y, pr, pl, "contact", "pairs[]", &n2)))
          return st;
        if (n2 != 2)
          return fmb_yaml_fail(y, FMB_ERR_INPUT, pl, "contact", "a pair names two shapes");
        for (int k = 0; k < 2; k++) {
          char nm[FMB_NAME_MAX];
          if ((st = fmb_yaml_string(y, fmb_yaml_item(pr, k), pl, "contact", "pairs[]", nm,
                                    sizeof nm)))
            return st;
          if ((sc->pair[i][k] = find_shape(sc, nm)) < 0)
            return fmb_yaml_fail(y, FMB_ERR_INPUT, pl, "contact", "no shape '%s' in geometry", nm);
        }
      }
      sc->n_pairs = cnt;
    }
    char law[32] = "hunt_crossley", meth[16] = "mpr";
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
    if ((st = get_num(y, c, "contact", "stiffness", 0, &sc->law.stiffness)) ||
        (st = get_num(y, c, "contact", "exponent", 0, &sc->law.exponent)) ||
        (st = get_num(y, c, "contact", "damping", 0, &sc->law.damping)) ||
        (st = get_num(y, c, "contact", "friction", 0, &sc->law.friction)) ||
        (st = get_num(y, c, "contact", "slip_velocity", 0, &sc->law.slip_velocity)))
      return st;
    fmb_error e2;
    if (fmb_contact_law_validate(&sc->law, &e2))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "contact", "%s", e2.msg);
  }
  struct fy_node *cl = fmb_yaml_get(root, "clearance", &line);
  if (cl) {
    char ma[CAP_MAX_SHAPES] = {0}, mb[CAP_MAX_SHAPES] = {0};
    if ((st = read_group(y, cl, "a", sc, ma)) || (st = read_group(y, cl, "b", sc, mb)) ||
        (st = get_num(y, cl, "clearance", "warn_distance", 0, &sc->warn_distance)))
      return st;
    for (int i = 0; i < sc->n_shapes; i++)
      for (int j = 0; j < sc->n_shapes; j++)
        if (ma[i] && mb[j] && i != j && sc->n_clear < CAP_MAX_CLEAR) {
          sc->clear[sc->n_clear][0] = i;
          sc->clear[sc->n_clear][1] = j;
          sc->n_clear++;
        }
  }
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
  if ((st = get_num(y, root, "", "t_final", 1, &sc->t_final)) ||
      (st = get_num(y, root, "", "dt", 1, &sc->dt)))
    return st;
  if (!(sc->t_final > 0) || !(sc->dt > 0) || sc->dt > sc->t_final)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, 1, "", "need t_final > 0 and 0 < dt <= t_final");
  sc->output_every = 1;
  double ev = 1;
  if ((st = get_num(y, root, "", "output_every", 0, &ev)))
    return st;
  if (!(ev >= 1) || ev != floor(ev))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, 1, "", "output_every must be an integer >= 1");
  sc->output_every = (int)ev;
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
  if ((n = fmb_yaml_get(root, "initial", &line)) && (st = read_initial(y, n, line, sc)))
    return st;
  /* joint control: tau = -kp (q - q0) - kd dq about the initial angles */
  if ((n = fmb_yaml_get(root, "joint_control", &line))) {
    int cl, cnt;
    struct fy_node *cs;
    if ((st = fmb_yaml_require(y, n, line, "joint_control", "coords", &cs, &cl)) ||
        (st = fmb_yaml_seq(y, cs, cl, "joint_control", "coords", &cnt)) ||
        (st = get_num(y, n, "joint_control", "kp", 1, &sc->kp)) ||
        (st = get_num(y, n, "joint_control", "kd", 1, &sc->kd)))
      return st;
    if (cnt > CAP_MAX_CTRL)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, cl, "joint_control", "too many coordinates");
    for (int i = 0; i < cnt; i++) {
      if ((st = fmb_yaml_string(y, fmb_yaml_item(cs, i), cl, "joint_control", "coords",
                                sc->ctrl_name[i], FMB_NAME_MAX)))
        return st;
      int iy = fmb_model_find_coord(m, sc->ctrl_name[i]);
      int h = iy >= 0 ? fmb_model_find_hinge(m, sc->ctrl_name[i]) : -1;
      if (h < 0 || fmb_model_hinge_type(m, h) != FMB_HINGE_REVOLUTE ||
          fmb_model_hinge_yoff(m, h) != iy)
        return fmb_yaml_fail(y, FMB_ERR_INPUT, cl, "joint_control",
                             "'%s' is not the coordinate of a revolute hinge", sc->ctrl_name[i]);
      sc->ctrl_ref[i] = sc->state0[iy];
    }
    sc->n_ctrl = cnt;
  }
  if ((n = fmb_yaml_get(root, "geometry", &line))) {
    int cnt;
    if ((st = fmb_yaml_seq(y, n, line, "", "geometry", &cnt)))
      return st;
    if (cnt > CAP_MAX_SHAPES)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "", "at most %d shapes", CAP_MAX_SHAPES);
    for (int i = 0; i < cnt; i++) {
      if ((st = read_shape(y, fmb_yaml_item(n, i), line, sc, i)))
        return st;
      sc->n_shapes = i + 1;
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

/* ---------------------------------------------------------------------------------------
 * The run
 * ------------------------------------------------------------------------------------- */

/* column kinds: those of fmb_csv_columns (run_common.h), then the capture run's own */
enum {
  C_TY = FMB_COL_STANDARD_END, /* target free-hinge coordinate after capture (idx 0-5) */
  C_TYD,                       /* its rate */
  C_PHASE,
  C_DEPTH,
  C_FORCE,
  C_CLEAR,
  C_LOSS
};

typedef struct {
  int kind, idx;
} col;

#define CAP_MAX_COLS 1024

/* Phase-dependent state of the run: the model in use and where each shape sits. */
typedef struct {
  const fmb_capture_scenario *sc;
  const fmb_model *m;
  fmb_data *d;
  int post;                       /* 0 before capture, 1 after */
  int shape_body[CAP_MAX_SHAPES]; /* body of each shape in the current model, -1 = B0 */
  double shape_off_R[CAP_MAX_SHAPES][9], shape_off_p[CAP_MAX_SHAPES][3]; /* body -> member */
  fmb_shape placed_def[CAP_MAX_SHAPES]; /* shapes re-expressed in the current body frame */
  int ctrl[CAP_MAX_CTRL];
  fmb_contact_pair pairs[CAP_MAX_PAIRS];
  fmb_contact_result last[CAP_MAX_PAIRS];
  int contact_fail;
  fmb_error contact_err;
} phase_ctx;

static int capture_inputs(double t, const double *state, double *tau, double *wrench, void *user) {
  phase_ctx *c = user;
  const fmb_capture_scenario *sc = c->sc;
  int ny = c->m->ny;
  (void)t;
  for (int i = 0; i < sc->n_ctrl; i++) {
    int iy = c->ctrl[i];
    tau[iy] += -sc->kp * (state[iy] - sc->ctrl_ref[i]) - sc->kd * state[ny + iy];
  }
  if (!c->post)
    for (int k = 0; k < sc->n_pairs; k++)
      if (fmb_contact_pair_eval(c->m, c->d, &c->pairs[k], &sc->ccd, wrench, &c->last[k],
                                &c->contact_err) != FMB_OK) {
        c->contact_fail = 1;
        return -1;
      }
  return 0;
}

/* Shapes, pairs and controlled coordinates in the current model. In the post model a shape on
 * the target body sits on the composite: its frame is composed with the weld (Rw, pw). */
static void setup_phase(phase_ctx *c, const double Rw[9], const double pw[3], int post_target) {
  const fmb_capture_scenario *sc = c->sc;
  for (int s = 0; s < sc->n_shapes; s++) {
    c->placed_def[s] = sc->shapes[s];
    const char *bn = sc->shape_body[s];
    if (c->post && !strcmp(bn, sc->target_body)) {
      c->shape_body[s] = post_target;
      fmb_shape *p = &c->placed_def[s];
      double t[3];
      m3_mul(p->R, Rw, sc->shapes[s].R);
      m3_mulv(t, Rw, sc->shapes[s].pos);
      v3_add(p->pos, pw, t);
    } else {
      c->shape_body[s] = body_or_b0(c->m, bn);
    }
  }
  for (int i = 0; i < sc->n_ctrl; i++)
    c->ctrl[i] = fmb_model_find_coord(c->m, sc->ctrl_name[i]);
  for (int k = 0; k < sc->n_pairs; k++) {
    int a = sc->pair[k][0], b = sc->pair[k][1];
    fmb_contact_pair p = {&c->placed_def[a], c->shape_body[a], &c->placed_def[b], c->shape_body[b],
                          sc->law};
    c->pairs[k] = p;
  }
}

static void pose_or_b0(const phase_ctx *c, int body, double p[3], double A[9]) {
  if (body < 0) {
    v3_set(p, 0, 0, 0);
    m3_identity(A);
  } else {
    fmb_data_body_pose(c->d, body, p, A);
  }
}

/* Least clearance over the monitored pairs at the kinematics in c->d. */
static double clearance(const phase_ctx *c, int *which) {
  const fmb_capture_scenario *sc = c->sc;
  double best = INFINITY;
  *which = -1;
  for (int k = 0; k < sc->n_clear; k++) {
    int a = sc->clear[k][0], b = sc->clear[k][1];
    double pa[3], Aa[9], pb[3], Ab[9];
    pose_or_b0(c, c->shape_body[a], pa, Aa);
    pose_or_b0(c, c->shape_body[b], pb, Ab);
    fmb_placed_shape sa, sb;
    fmb_shape_place(&c->placed_def[a], pa, Aa, &sa);
    fmb_shape_place(&c->placed_def[b], pb, Ab, &sb);
    fmb_proximity pr;
    fmb_error e;
    if (fmb_shape_proximity(&sa, &sb, &sc->ccd, &pr, &e) != FMB_OK)
      continue;
    if (pr.distance < best)
      best = pr.distance, *which = k;
  }
  return best;
}

/* Gripper frame in the grasp frame: offset and rotation angle. */
static void grip_in_grasp(const phase_ctx *c, int gbody, int tbody, const double *tR,
                          const double *tp, double off[3], double *angle) {
  const fmb_capture_scenario *sc = c->sc;
  double rb[3], Ab[9], rt[3], At[9], AG[9], rG[3], AN[9], rN[3], tmp[3], Arel[9];
  fmb_data_body_pose(c->d, gbody, rb, Ab);
  m3_mul(AG, Ab, sc->grip_R);
  m3_mulv(tmp, Ab, sc->grip_pos);
  v3_add(rG, rb, tmp);
  fmb_data_body_pose(c->d, tbody, rt, At);
  if (tR) { /* target frame from the composite: At = Ac Rw, rt = rc + Ac pw */
    double Ac[9];
    memcpy(Ac, At, sizeof Ac);
    m3_mul(At, Ac, tR);
    m3_mulv(tmp, Ac, tp);
    v3_add(rt, rt, tmp);
  }
  m3_mul(AN, At, sc->grasp_R);
  m3_mulv(tmp, At, sc->grasp_pos);
  v3_add(rN, rt, tmp);
  v3_sub(tmp, rG, rN);
  m3_tmulv(off, AN, tmp);
  /* Arel = AN^T AG, angle from its trace */
  double ANt[9];
  m3_transpose(ANt, AN);
  m3_mul(Arel, ANt, AG);
  double ct = 0.5 * (Arel[0] + Arel[4] + Arel[8] - 1);
  *angle = acos(ct > 1 ? 1 : (ct < -1 ? -1 : ct));
}

static int resolve_col(const char *nm, const fmb_model *m, const fmb_capture_scenario *sc,
                       const fmb_model *pre, col *out) {
  out->idx = 0;
  if (!strcmp(nm, "t"))
    return out->kind = FMB_COL_T, 1;
  int iy = fmb_model_find_coord(m, nm);
  if (iy >= 0)
    return out->kind = FMB_COL_Y, out->idx = iy, 1;
  if (nm[0] == 'd' && (iy = fmb_model_find_coord(m, nm + 1)) >= 0)
    return out->kind = FMB_COL_YD, out->idx = iy, 1;
  /* target free-hinge coordinates after capture */
  int tb = fmb_model_find_body(pre, sc->target_body), yo = fmb_model_hinge_yoff(pre, tb);
  for (int k = 0; k < 6; k++) {
    const char *cn = fmb_model_coord_name(pre, yo + k);
    if (!strcmp(nm, cn))
      return out->kind = C_TY, out->idx = k, 1;
    if (nm[0] == 'd' && !strcmp(nm + 1, cn))
      return out->kind = C_TYD, out->idx = k, 1;
  }
  if (fmb_column_parse_vector(nm, &out->kind, &out->idx))
    return 1;
  static const struct {
    const char *n;
    int k;
  } fixed[] = {{"energy_kinetic", FMB_COL_EK}, {"energy_elastic", FMB_COL_EE},
               {"energy_total", FMB_COL_ET},   {"work_input", FMB_COL_WI},
               {"work_damping", FMB_COL_WD},   {"phase", C_PHASE},
               {"contact_depth", C_DEPTH},     {"contact_force", C_FORCE},
               {"clearance_min", C_CLEAR},     {"energy_capture_loss", C_LOSS}};
  for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
    if (!strcmp(nm, fixed[k].n))
      return out->kind = fixed[k].k, 1;
  if (!strncmp(nm, "tau_", 4) && (iy = fmb_model_find_coord(m, nm + 4)) >= 0)
    return out->kind = FMB_COL_TAU, out->idx = iy, 1;
  if (!strncmp(nm, "tip", 3)) {
    char bn[FMB_NAME_MAX];
    size_t L = strlen(nm);
    if (L > 5 && !strcmp(nm + L - 2, "_y")) {
      snprintf(bn, sizeof bn, "B%.*s", (int)(L - 5), nm + 3);
      int b = fmb_model_find_body(m, bn);
      if (b >= 0)
        return out->kind = FMB_COL_TIP, out->idx = b, 1;
    }
  }
  return 0;
}

typedef struct {
  double depth, force, clear, loss;
  int phase;
  double tq[6], tqd[6]; /* target free-hinge state after capture */
} row_extra;

static fmb_status write_row(FILE *fp, const phase_ctx *c, const col *cols, int ncols,
                            const fmb_outputs *o, const row_extra *x) {
  const fmb_model *m = c->m;
  const double *s = fmb_data_state_const(c->d);
  int ny = m->ny;
  fmb_csv_row row;
  fmb_csv_row_begin(&row, fp);
  for (int k = 0; k < ncols; k++) {
    double v = 0;
    int i = cols[k].idx;
    switch (cols[k].kind) {
    case C_TY:
      v = x->tq[i];
      break;
    case C_TYD:
      v = x->tqd[i];
      break;
    case FMB_COL_TAU:
      for (int j = 0; j < c->sc->n_ctrl; j++)
        if (c->ctrl[j] == i)
          v = -c->sc->kp * (s[i] - c->sc->ctrl_ref[j]) - c->sc->kd * s[ny + i];
      break;
    case C_PHASE:
      v = x->phase;
      break;
    case C_DEPTH:
      v = x->depth;
      break;
    case C_FORCE:
      v = x->force;
      break;
    case C_CLEAR:
      v = x->clear;
      break;
    case C_LOSS:
      v = x->loss;
      break;
    default:
      v = fmb_column_value(m, c->d, o, cols[k].kind, i);
      break;
    }
    fmb_csv_row_put(&row, v);
  }
  fmb_csv_row_end(&row);
  return ferror(fp) ? FMB_ERR_IO : FMB_OK;
}

/* An error of the run, naming where (a field, a body or the CSV) */
static fmb_status run_fail(fmb_error *err, fmb_status st, const char *where, const char *msg) {
  return fmb_errorf(err, st, "", 0, where, "%s", msg);
}

static double n3(const double *v) {
  return sqrt(v3_dot(v, v));
}

/* Target free-hinge state after capture, from the composite's motion and the weld. */
static void target_state(const phase_ctx *c, int comp, const double Rw[9], const double pw[3],
                         const double *ref, double q[6], double qd[6]) {
  double rc[3], Ac[9], At[9], rt[3], tmp[3], v[3];
  fmb_data_body_pose(c->d, comp, rc, Ac);
  m3_mul(At, Ac, Rw);
  m3_mulv(tmp, Ac, pw);
  v3_add(rt, rc, tmp);
  fmb_data_point_velocity(c->m, c->d, comp, rt, v);
  const double *w = c->d->V + c->m->body[comp].voff + 3;
  fmb_frame_to_free_hinge_coords(rt, At, v, w, ref, q, qd);
}

typedef struct {
  char names[CAP_MAX_COLS][FMB_NAME_MAX];
  col cpre[CAP_MAX_COLS], cpost[CAP_MAX_COLS];
  phase_ctx c;
} capture_ws;

fmb_status fmb_capture_run(const fmb_capture_scenario *sc, const fmb_run_options *ro,
                           const char *csv_path, fmb_capture_run_report *rep, fmb_error *err) {
  fmb_capture_run_report local_rep;
  if (!rep)
    rep = &local_rep;
  memset(rep, 0, sizeof *rep);
  fmb_error_clear(err);
  const fmb_model *pre = sc->model;
  double dt = ro && ro->dt_set ? ro->dt : sc->dt;
  double tf = ro && ro->t_final_set ? ro->t_final : sc->t_final;
  int every = ro && ro->output_every_set ? ro->output_every : sc->output_every;
  fmb_method method = ro && ro->method_set ? ro->method : sc->method;
  fmb_options opt = fmb_run_path(&sc->options, ro);
  if (!(dt > 0) || !(tf > 0) || every < 1)
    return run_fail(err, FMB_ERR_INPUT, "dt", "dt and t_final must be > 0, output_every >= 1");
  char msg[1400];
  for (int b = 0; b < pre->n; b++)
    for (int k = 0; k < pre->body[b].nmodes; k++)
      if (pre->body[b].omega[k] * dt > opt.max_omega_dt) {
        snprintf(msg, sizeof msg, "dt = %g s is too large for mode %d of %s (omega dt = %.3g)", dt,
                 k + 1, pre->body[b].name, pre->body[b].omega[k] * dt);
        return run_fail(err, FMB_ERR_INPUT, pre->body[b].name, msg);
      }
  /* --- columns: the scene's (a superset of the post-impact set), then the capture ones --- */
  /* the run's tables and phase context live in one allocation, so that runs are
   * independent (no static state) and nothing is allocated in the loop */
  capture_ws *ws = calloc(1, sizeof *ws);
  if (!ws)
    return run_fail(err, FMB_ERR_NOMEM, "", "out of memory for the capture run");
  char(*names)[FMB_NAME_MAX] = ws->names;
  col *cpre = ws->cpre, *cpost = ws->cpost;
  int nc = fmb_csv_columns(pre, names, CAP_MAX_COLS - 5);
  if (nc > CAP_MAX_COLS - 5) {
    free(ws);
    return run_fail(err, FMB_ERR_INPUT, "columns", "too many columns");
  }
  static const char *extra[5] = {"phase", "contact_depth", "contact_force", "clearance_min",
                                 "energy_capture_loss"};
  for (int k = 0; k < 5; k++)
    snprintf(names[nc++], FMB_NAME_MAX, "%s", extra[k]);
  for (int k = 0; k < nc; k++)
    if (!resolve_col(names[k], pre, sc, pre, &cpre[k])) {
      fmb_status fs = run_fail(err, FMB_ERR_INPUT, names[k], "column cannot be resolved");
      free(ws);
      return fs;
    }
  /* --- pre-impact setup --- */
  int tb = fmb_model_find_body(pre, sc->target_body),
      gb = fmb_model_find_body(pre, sc->gripper_body);
  fmb_data *d = fmb_data_create(pre, &opt, err), *dpost = NULL;
  fmb_stepper *stp = d ? fmb_stepper_create(method, pre->nstate) : NULL;
  fmb_model_spec *pspec = NULL;
  fmb_model *post = NULL;
  phase_ctx *cp = &ws->c;
  cp->sc = sc, cp->m = pre, cp->d = d;
  FILE *fp = NULL;
  fmb_status st = FMB_OK;
  if (!d || !stp) {
    st = d ? run_fail(err, FMB_ERR_NOMEM, "", "cannot create the integrator") : err->status;
    goto done;
  }
  memcpy(d->state, sc->state0, sizeof(double) * (size_t)pre->nstate);
  d->t = 0;
  setup_phase(cp, NULL, NULL, -1);
  fmb_data_set_input(d, capture_inputs, cp);
  if (csv_path) {
    snprintf(rep->run.out_path, sizeof rep->run.out_path, "%s.partial", csv_path);
    if (!(fp = fopen(rep->run.out_path, "w"))) {
      snprintf(msg, sizeof msg, "cannot open '%s' for writing", rep->run.out_path);
      st = run_fail(err, FMB_ERR_IO, rep->run.out_path, msg);
      goto done;
    }
    fmb_csv_write_header(fp, names, nc);
  }
  long nsteps = (long)ceil(tf / dt - 1e-9);
  rep->run.dt = dt;
  rep->clearance_min = INFINITY;
  rep->t_first_warning = NAN;
  double t0 = fmb_now_s(), Rw[9], pw[3], loss = 0, last_euler[3] = {0, 0, 0};
  int comp = -1;
  fmb_outputs o0 = {0}, o = {0};
  double pmax = 0, lmax = 0, dp = 0, dl = 0;
  row_extra x;
  memset(&x, 0, sizeof x);
  const col *cols = cpre;
  for (long k = 0; k <= nsteps; k++) {
    if (k > 0) {
      double t_next = (k == nsteps) ? tf : (double)k * dt;
      if ((st = fmb_step(cp->m, d, stp, t_next - d->t, err)) != FMB_OK)
        break;
      d->t = t_next;
      rep->run.steps++;
    }
    if ((st = fmb_outputs_eval(cp->m, d, &o, err)) != FMB_OK)
      break;
    if (k == 0)
      o0 = o;
    /* contact state at the step end (kinematics of d are current) */
    x.depth = 0, x.force = 0;
    if (!cp->post)
      for (int p = 0; p < sc->n_pairs; p++) {
        fmb_contact_result r;
        fmb_error e2;
        if (fmb_contact_pair_eval(cp->m, d, &cp->pairs[p], &sc->ccd, NULL, &r, &e2) == FMB_OK &&
            r.prox.intersecting) {
          x.depth = fmax(x.depth, -r.prox.distance);
          x.force += r.fn;
          if (!rep->contact)
            rep->contact = 1, rep->t_contact = d->t;
        }
      }
    rep->max_depth = fmax(rep->max_depth, x.depth);
    rep->max_force = fmax(rep->max_force, x.force);
    if (k > 0 && !cp->post)
      rep->contact_impulse += x.force * dt;
    int which;
    x.clear = sc->n_clear ? clearance(cp, &which) : NAN;
    if (sc->n_clear && x.clear < rep->clearance_min) {
      rep->clearance_min = x.clear, rep->t_clearance_min = d->t;
      int a = sc->clear[which][0], b = sc->clear[which][1];
      snprintf(rep->clearance_pair, sizeof rep->clearance_pair, "%s-%s", sc->shapes[a].name,
               sc->shapes[b].name);
    }
    if (sc->n_clear && x.clear < sc->warn_distance) {
      if (!rep->clearance_warnings)
        rep->t_first_warning = d->t;
      rep->clearance_warnings++;
    }
    x.phase = cp->post ? 2 : (x.depth > 0 ? 1 : 0);
    x.loss = loss;
    if (cp->post)
      target_state(cp, comp, Rw, pw, last_euler, x.tq, x.tqd);
    else
      v3_copy(last_euler, d->state + pre->hinge[tb].yoff + 3);
    for (int r = 0; r < 3; r++) {
      dp = fmax(dp, fabs(o.momentum[r] - o0.momentum[r]));
      dl = fmax(dl, fabs(o.angmom[r] - o0.angmom[r]));
    }
    pmax = fmax(pmax, o.momentum_scale);
    lmax = fmax(lmax, o.angmom_scale);
    /* capture check on the pre-impact scene */
    double off[3], ang = 0;
    int capture_now = 0;
    if (!cp->post) {
      grip_in_grasp(cp, gb, tb, NULL, NULL, off, &ang);
      capture_now = fabs(off[0]) <= sc->box[0] && fabs(off[1]) <= sc->box[1] &&
                    fabs(off[2]) <= sc->box[2] && ang <= sc->max_angle;
    }
    if (fp && (k % every == 0 || k == nsteps || capture_now)) {
      if ((st = write_row(fp, cp, cols, nc, &o, &x)) != FMB_OK) {
        run_fail(err, st, rep->run.out_path, "error writing the CSV file");
        break;
      }
      rep->run.rows++;
    }
    if (!capture_now || k == nsteps)
      continue;
    /* --- the capture event: weld, compile, map the state (allocates, once) --- */
    rep->captured = 1;
    rep->t_capture = d->t;
    v3_copy(rep->capture_offset, off);
    rep->capture_angle = ang;
    if (!(pspec = fmb_capture_weld_spec(sc->spec, pre, d, sc->target_body, sc->gripper_body,
                                        sc->grip_pos, err)) ||
        !(post = fmb_model_compile(pspec, err)) || !(dpost = fmb_data_create(post, &opt, err))) {
      st = err->status;
      break;
    }
    for (int h = 0; h < pspec->n_hinges; h++)
      if (!strcmp(pspec->hinges[h].child, sc->target_body)) {
        double Da[3];
        memcpy(Rw, pspec->hinges[h].D0, sizeof Rw);
        m3_mulv(Da, Rw, pspec->hinges[h].a);
        v3_add(pw, pspec->hinges[h].p, Da);
      }
    if ((st = fmb_capture_map_state(pre, d, post, dpost, sc->target_body, sc->gripper_body,
                                    &rep->capture, err)) != FMB_OK)
      break;
    loss = rep->capture.energy_lost;
    rep->n_post =
        post->ny < FMB_CAPTURE_MAX_REPORT_COORDS ? post->ny : FMB_CAPTURE_MAX_REPORT_COORDS;
    for (int i = 0; i < rep->n_post; i++) {
      snprintf(rep->post_names[i], FMB_NAME_MAX, "%s", post->coord_name[i]);
      rep->post_rates[i] = dpost->state[post->ny + i];
    }
    fmb_stepper_free(stp);
    stp = fmb_stepper_create(method, post->nstate);
    fmb_data_free(d);
    d = dpost;
    dpost = NULL;
    cp->m = post, cp->d = d, cp->post = 1;
    comp = fmb_model_find_body(post, sc->gripper_body);
    setup_phase(cp, Rw, pw, comp);
    fmb_data_set_input(d, capture_inputs, cp);
    for (int i = 0; i < nc; i++)
      if (!resolve_col(names[i], post, sc, pre, &cpost[i])) {
        st = run_fail(err, FMB_ERR_INPUT, names[i], "column cannot be resolved after capture");
        break;
      }
    if (st || !stp) {
      st = st ? st : run_fail(err, FMB_ERR_NOMEM, "", "cannot create the integrator");
      break;
    }
    cols = cpost;
    /* the first post-impact row, at the same time */
    if ((st = fmb_outputs_eval(cp->m, d, &o, err)) != FMB_OK)
      break;
    x.phase = 2, x.depth = 0, x.force = 0, x.loss = loss;
    target_state(cp, comp, Rw, pw, last_euler, x.tq, x.tqd);
    if (fp) {
      if ((st = write_row(fp, cp, cols, nc, &o, &x)) != FMB_OK) {
        run_fail(err, st, rep->run.out_path, "error writing the CSV file");
        break;
      }
      rep->run.rows++;
    }
  }
  if (cp->contact_fail && st != FMB_OK)
    *err = cp->contact_err;
  rep->run.wall_s = fmb_now_s() - t0;
  rep->run.t_end = d->t;
  rep->run.momentum_drift = dp / fmax(fmax(n3(o0.momentum), pmax), 1e-300);
  rep->run.angmom_drift = dl / fmax(fmax(n3(o0.angmom), lmax), 1e-300);
done:
  if (fp && fclose(fp) != 0 && st == FMB_OK)
    st = run_fail(err, FMB_ERR_IO, rep->run.out_path, "error writing the CSV file");
  if (st == FMB_OK) {
    rep->run.completed = 1;
    if (csv_path) {
      if (rename(rep->run.out_path, csv_path) != 0) {
        snprintf(msg, sizeof msg, "cannot rename '%s' to '%s'", rep->run.out_path, csv_path);
        st = run_fail(err, FMB_ERR_IO, csv_path, msg);
      } else {
        snprintf(rep->run.out_path, sizeof rep->run.out_path, "%s", csv_path);
      }
    }
  } else if (csv_path && fp) {
    size_t len = strlen(err->msg);
    snprintf(err->msg + len, sizeof err->msg - len,
             "; run stopped at t = %.6g s of %g s, the %ld rows computed are kept in '%s'",
             d ? d->t : 0.0, tf, rep->run.rows, rep->run.out_path);
  }
  fmb_stepper_free(stp);
  fmb_data_free(d);
  fmb_data_free(dpost);
  fmb_model_free(post);
  fmb_capture_spec_free(pspec);
  free(ws);
  return st;
}
