/* The `mission:` section of a scenario file (docs/missions.md): plan, control, locking,
 * held coordinates and base mode. The scenario loader only accepts the key and records its
 * line; this file re-reads the scenario's YAML and resolves every name against the model.
 * Every error names the scenario file, the line and the field. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/mission.h"
#include "io/yaml_read.h"
#include "util/bounds.h"
#include "util/suggest.h"

static const double deg = 3.14159265358979323846 / 180.0;

static const char *const mission_keys[] = {"joints", "plan", "control", "lock_after_motion",
                                           "hold",   "base", NULL};
static const char *const plan_keys[] = {
    "type",      "profile", "duration",      "final",       "final_deg", "center", "radius",
    "phi_start", "phi_end", "phi_start_deg", "phi_end_deg", "task_body", "ik",     NULL};
static const char *const ik_keys[] = {
    "damping",        "nullspace_gain", "tolerance_m", "tolerance_rad",
    "max_iterations", "sample_dt",      NULL};
static const char *const control_keys[] = {"mode", "rate_hz",      "period", "kp",
                                           "kd",   "torque_limit", NULL};
static const char *const base_keys[] = {"mode", "kp", "kd", "torque_limit", NULL};

int fmb_scenario_has_mission(const fmb_scenario *sc) {
  return sc && sc->mission_line > 0;
}

/* Optional number; *present says whether it was there. */
static fmb_status opt_num(const fmb_yaml *y, struct fy_node *map, const char *where,
                          const char *key, double *v, int *present) {
  int line;
  struct fy_node *n = fmb_yaml_get(map, key, &line);
  if (present)
    *present = n != NULL;
  return n ? fmb_yaml_number(y, n, line, where, key, v) : FMB_OK;
}

static fmb_status positive(const fmb_yaml *y, struct fy_node *map, const char *where,
                           const char *key, double v) {
  int line;
  if (!fmb_yaml_get(map, key, &line))
    return FMB_OK;
  if (!(v > 0) || !isfinite(v))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be finite and > 0, got %.17g", key,
                         v);
  return FMB_OK;
}

/* An optional value of map within [lo, hi] (unit for the message); absent: v unchanged. */
static fmb_status opt_range(const fmb_yaml *y, struct fy_node *map, const char *where,
                            const char *key, double lo, double hi, const char *unit, double *v,
                            int *present) {
  int line, here;
  fmb_status st = opt_num(y, map, where, key, v, &here);
  if (present)
    *present = here;
  if (st || !here)
    return st;
  fmb_yaml_get(map, key, &line);
  if (!(*v >= lo && *v <= hi))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where,
                         "%s = %.6g is out of its range [%g, %g]%s%s (beyond it the values it "
                         "enters overflow or lose their meaning)",
                         key, *v, lo, hi, unit[0] ? " " : "", unit);
  return FMB_OK;
}

static const char *coord_next(int i, void *m) {
  return i < fmb_model_ny(m) ? fmb_model_coord_name(m, i) : NULL;
}
static const char *body_next(int i, void *m) {
  return i < fmb_model_nbody(m) ? fmb_model_body_name(m, i) : NULL;
}
/* " (did you mean 'x'?)" for the closest name next gives, or "". */
static const char *hint(const char *name, const char *(*next)(int, void *), const void *m,
                        char *buf, size_t n) {
  const char *c = fmb_suggest(name, next, (void *)m);
  snprintf(buf, n, c ? " (did you mean '%s'?)" : "%s", c ? c : "");
  return buf;
}

/* A number (same for every joint) or a list of n numbers, each at most bound. */
static fmb_status per_joint(const fmb_yaml *y, struct fy_node *map, const char *where,
                            const char *key, int n, double *out, int need_positive, double bound) {
  int line;
  struct fy_node *v = fmb_yaml_get(map, key, &line);
  fmb_status st;
  if (!v)
    return FMB_OK;
  if (fy_node_is_scalar(v)) {
    double x;
    if ((st = fmb_yaml_number(y, v, line, where, key, &x)))
      return st;
    for (int k = 0; k < n; k++)
      out[k] = x;
  } else if ((st = fmb_yaml_vec(y, v, line, where, key, n, out))) {
    return st;
  }
  for (int k = 0; k < n; k++) {
    if (need_positive ? !(out[k] > 0) : !(out[k] >= 0))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s[%d] must be %s, got %.17g", key, k,
                           need_positive ? "> 0" : ">= 0", out[k]);
    char f[FMB_NAME_MAX + 16];
    snprintf(f, sizeof f, "%s[%d]", key, k);
    if ((st = fmb_yaml_bound(y, line, where, f, out[k], bound, "")))
      return st;
  }
  return FMB_OK;
}

static fmb_status choice(const fmb_yaml *y, struct fy_node *map, const char *where, const char *key,
                         const char *const *names, int *out) {
  int line;
  char buf[40];
  struct fy_node *n = fmb_yaml_get(map, key, &line);
  if (!n)
    return FMB_OK;
  fmb_status st = fmb_yaml_string(y, n, line, where, key, buf, sizeof buf);
  if (st)
    return st;
  for (int k = 0; names[k]; k++)
    if (!strcmp(buf, names[k])) {
      *out = k;
      return FMB_OK;
    }
  char list[200] = "";
  for (int k = 0; names[k]; k++)
    snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k ? ", " : "", names[k]);
  return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s must be one of %s, got '%s'", key, list,
                       buf);
}

/* A list of coordinate names resolved against the model. */
static fmb_status coord_list(const fmb_yaml *y, const fmb_model *m, struct fy_node *seq, int line,
                             const char *where, const char *key, int *n, int *iy) {
  int count;
  fmb_status st = fmb_yaml_seq(y, seq, line, where, key, &count);
  if (st)
    return st;
  if (count > FMB_MISSION_MAX_JOINTS)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, where, "%s: at most %d coordinates, found %d", key,
                         FMB_MISSION_MAX_JOINTS, count);
  for (int k = 0; k < count; k++) {
    struct fy_node *it = fmb_yaml_item(seq, k);
    int iline = fmb_yaml_line(it, line);
    char name[FMB_NAME_MAX], f[40];
    snprintf(f, sizeof f, "%s[%d]", key, k);
    if ((st = fmb_yaml_string(y, it, iline, where, f, name, sizeof name)))
      return st;
    int c = fmb_model_find_coord(m, name);
    char h[FMB_NAME_MAX + 32];
    if (c < 0)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, iline, where, "%s: model %s has no coordinate '%s'%s",
                           f, fmb_model_name(m), name, hint(name, coord_next, m, h, sizeof h));
    for (int j = 0; j < k; j++)
      if (iy[j] == c)
        return fmb_yaml_fail(y, FMB_ERR_INPUT, iline, where, "%s: '%s' is listed twice", f, name);
    iy[k] = c;
  }
  *n = count;
  return FMB_OK;
}

/* Frame of body `name` in the frame of the compiled body it is welded to: follow fixed
 * hinges in the model file, x_parent = D0 x_child + (p + D0 a) (as the model compiler does). */
static fmb_status resolve_task_body(const fmb_yaml *y, const fmb_scenario *sc, const char *name,
                                    int line, fmb_mission *ms) {
  const fmb_model *m = sc->model;
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, t[3] = {0, 0, 0};
  int b = fmb_model_find_body(m, name);
  if (b >= 0) {
    ms->task_body = b;
    memcpy(ms->task_offset, t, sizeof t);
    memcpy(ms->task_rot, R, sizeof R);
    return FMB_OK;
  }
  fmb_error e2;
  fmb_model_spec *spec = fmb_model_spec_load(sc->model_file, &e2);
  if (!spec)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "mission.plan", "cannot re-read model '%s'",
                         sc->model_file);
  char cur[FMB_NAME_MAX];
  snprintf(cur, sizeof cur, "%s", name);
  fmb_status st = FMB_OK;
  for (int guard = 0; guard < spec->n_hinges + 1; guard++) {
    if ((b = fmb_model_find_body(m, cur)) >= 0)
      break;
    const fmb_hinge_spec *h = NULL;
    for (int j = 0; j < spec->n_hinges; j++)
      if (!strcmp(spec->hinges[j].child, cur))
        h = &spec->hinges[j];
    if (!h || h->type != FMB_HINGE_FIXED) {
      char hb[FMB_NAME_MAX + 32];
      st = fmb_yaml_fail(y, FMB_ERR_INPUT, line, "mission.plan",
                         "task_body '%s' is neither a body of model %s nor welded to one%s", name,
                         fmb_model_name(m), hint(name, body_next, m, hb, sizeof hb));
      break;
    }
    double R2[9], t2[3];
    for (int i = 0; i < 3; i++) {
      t2[i] = h->p[i];
      for (int k = 0; k < 3; k++) {
        t2[i] += h->D0[3 * i + k] * (t[k] + h->a[k]);
        R2[3 * i + k] = 0;
        for (int l = 0; l < 3; l++)
          R2[3 * i + k] += h->D0[3 * i + l] * R[3 * l + k];
      }
    }
    memcpy(R, R2, sizeof R);
    memcpy(t, t2, sizeof t);
    snprintf(cur, sizeof cur, "%s", h->parent);
  }
  fmb_model_spec_free(spec);
  if (st)
    return st;
  if (b < 0)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "mission.plan",
                         "task_body '%s': weld chain does not end at a body", name);
  ms->task_body = b;
  memcpy(ms->task_offset, t, sizeof t);
  memcpy(ms->task_rot, R, sizeof R);
  return FMB_OK;
}

/* The default hold list: every revolute or prismatic coordinate that is not one of the joints.
 * Returns their count, which may exceed what the list holds (FMB_MISSION_MAX_JOINTS). */
static int default_hold(const fmb_model *m, fmb_mission *ms) {
  int nh = 0;
  for (int j = 0; j < fmb_model_nhinge(m); j++) {
    fmb_hinge_type type = fmb_model_hinge_type(m, j);
    if (type != FMB_HINGE_REVOLUTE && type != FMB_HINGE_PRISMATIC)
      continue;
    int c = fmb_model_hinge_yoff(m, j), is_joint = 0;
    for (int k = 0; k < ms->n_joints; k++)
      is_joint |= ms->joint_iy[k] == c;
    if (!is_joint && nh < FMB_MISSION_MAX_JOINTS)
      ms->hold_iy[nh] = c;
    nh += !is_joint;
  }
  ms->n_hold = nh < FMB_MISSION_MAX_JOINTS ? nh : FMB_MISSION_MAX_JOINTS;
  return nh;
}

static void mission_defaults(const fmb_scenario *sc, fmb_mission *ms) {
  const fmb_model *m = sc->model;
  memset(ms, 0, sizeof *ms);
  snprintf(ms->file, sizeof ms->file, "%s", sc->file);
  ms->line = sc->mission_line;
  for (int k = 0; k < 7; k++) {
    char nm[16];
    snprintf(nm, sizeof nm, "theta%d", k + 1);
    int c = fmb_model_find_coord(m, nm);
    if (c >= 0)
      ms->joint_iy[ms->n_joints++] = c;
  }
  ms->plan = FMB_PLAN_JOINT;
  ms->profile = FMB_PROFILE_CUBIC;
  ms->circle.radius = 1.0;
  ms->task_body = -1;
  for (int i = 0; i < 9; i++)
    ms->task_rot[i] = (i % 4 == 0);
  fmb_ik_options_default(&ms->ik);
  ms->ik_sample_dt = 0.05;
  ms->control = FMB_CONTROL_PRESCRIBED;
  ms->control_dt = 0; /* 0: the integration step */
  for (int k = 0; k < FMB_MISSION_MAX_JOINTS; k++) {
    ms->kp[k] = 100.0;
    ms->kd[k] = 20.0;
    ms->tau_max[k] = INFINITY;
  }
  ms->lock_after_motion = 1;
  /* default hold: every revolute or prismatic coordinate that is not a joint (the solar-wing
   * hinges) */
  default_hold(m, ms);
  ms->base = FMB_BASE_FREE;
  ms->base_gains.kp = 1000.0;
  ms->base_gains.kd = 2000.0;
  ms->base_gains.torque_max = INFINITY;
}

/* A joint plan: the final joint angles, final (rad) or final_deg. */
static fmb_status read_joint_plan(const fmb_yaml *y, struct fy_node *p, int line, const char *w,
                                  fmb_mission *ms) {
  static const char *const circle_only[] = {
      "center",      "radius",    "phi_start", "phi_end", "phi_start_deg",
      "phi_end_deg", "task_body", "ik",        NULL};
  int tl, k;
  for (int i = 0; circle_only[i]; i++)
    if (fmb_yaml_get(p, circle_only[i], &tl))
      return fmb_yaml_fail(y, FMB_ERR_INPUT, tl, w,
                           "'%s' belongs to a circle plan, not a joint plan", circle_only[i]);
  struct fy_node *f = fmb_yaml_get(p, "final", &tl);
  struct fy_node *fd = fmb_yaml_get(p, "final_deg", &k);
  if (!f == !fd)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, w,
                         "a joint plan needs exactly one of final (rad) or final_deg, with %d "
                         "values (one per joint)",
                         ms->n_joints);
  if (fd)
    tl = k;
  fmb_status st =
      fmb_yaml_vec(y, f ? f : fd, tl, w, f ? "final" : "final_deg", ms->n_joints, ms->q_final);
  for (int i = 0; !st && i < ms->n_joints; i++) {
    char field[32];
    snprintf(field, sizeof field, "%s[%d]", f ? "final" : "final_deg", i);
    st = fmb_yaml_bound(y, tl, w, field, ms->q_final[i],
                        f ? FMB_BOUND_ANGLE : FMB_BOUND_ANGLE / deg, f ? "rad" : "deg");
  }
  if (st)
    return st;
  if (fd)
    for (int i = 0; i < ms->n_joints; i++)
      ms->q_final[i] *= deg;
  return FMB_OK;
}

/* The circle's angle range: phi_start / phi_end in rad or _deg (default 2 pi to 0). */
static fmb_status read_circle_phi(const fmb_yaml *y, struct fy_node *p, int line, const char *w,
                                  fmb_mission *ms) {
  double phi[2] = {2 * 180.0 * deg, 0.0};
  const char *names[2][2] = {{"phi_start", "phi_start_deg"}, {"phi_end", "phi_end_deg"}};
  for (int i = 0; i < 2; i++) {
    double v;
    int pr, prd;
    fmb_status st =
        opt_range(y, p, w, names[i][0], -FMB_BOUND_ANGLE, FMB_BOUND_ANGLE, "rad", &v, &pr);
    if (st)
      return st;
    if (pr)
      phi[i] = v;
    if ((st = opt_range(y, p, w, names[i][1], -FMB_BOUND_ANGLE / deg, FMB_BOUND_ANGLE / deg, "deg",
                        &v, &prd)))
      return st;
    if (pr && prd)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, line, w, "give %s or %s, not both", names[i][0],
                           names[i][1]);
    if (prd)
      phi[i] = v * deg;
  }
  fmb_poly_init(&ms->circle.phi, ms->profile, phi[0], phi[1], ms->t_move);
  return FMB_OK;
}

/* The circle plan's inverse kinematics settings (mission.plan.ik). */
static fmb_status read_ik(const fmb_yaml *y, struct fy_node *ik, int tl, const char *w,
                          fmb_mission *ms) {
  const char *wi = "mission.plan.ik";
  int present, kl;
  fmb_status st;
  if ((st = fmb_yaml_map(y, ik, tl, w, "ik")))
    return st;
  tl = fmb_yaml_line(ik, tl);
  if ((st = fmb_yaml_check_keys(y, ik, tl, wi, ik_keys)))
    return st;
  struct fy_node *n;
  /* the damping enters squared (damped least squares); tolerances > 0 */
  if ((st = opt_range(y, ik, wi, "damping", 0, 1e6, "", &ms->ik.damping, &present)) ||
      (st = opt_range(y, ik, wi, "nullspace_gain", 0, 1, "", &ms->ik.nullspace_gain, &present)) ||
      (st = opt_range(y, ik, wi, "tolerance_m", 0, FMB_BOUND_LENGTH, "m", &ms->ik.tol_pos,
                      &present)) ||
      (st = positive(y, ik, wi, "tolerance_m", ms->ik.tol_pos)) ||
      (st = opt_range(y, ik, wi, "tolerance_rad", 0, FMB_BOUND_ANGLE, "rad", &ms->ik.tol_rot,
                      &present)) ||
      (st = positive(y, ik, wi, "tolerance_rad", ms->ik.tol_rot)) ||
      (st = opt_range(y, ik, wi, "sample_dt", 0, FMB_BOUND_TIME, "s", &ms->ik_sample_dt,
                      &present)) ||
      (st = positive(y, ik, wi, "sample_dt", ms->ik_sample_dt)))
    return st;
  if ((n = fmb_yaml_get(ik, "max_iterations", &kl))) {
    long k;
    if ((st = fmb_yaml_int(y, n, kl, wi, "max_iterations", &k)))
      return st;
    if (k < 1 || k > 1000000)
      return fmb_yaml_fail(y, FMB_ERR_INPUT, kl, wi,
                           "max_iterations must be in [1, 1000000], got %ld", k);
    ms->ik.max_iter = (int)k;
  }
  return FMB_OK;
}

/* A circle plan (eq. 129-138): center, radius, the angle range, the task body, the IK. */
static fmb_status read_circle_plan(const fmb_yaml *y, const fmb_scenario *sc, struct fy_node *p,
                                   int line, const char *w, fmb_mission *ms) {
  struct fy_node *n;
  int tl;
  fmb_status st;
  if (fmb_yaml_get(p, "final", &tl) || fmb_yaml_get(p, "final_deg", &tl))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, tl, w, "final/final_deg belong to a joint plan");
  if ((st = fmb_yaml_require(y, p, line, w, "center", &n, &tl)) ||
      (st = fmb_yaml_vec(y, n, tl, w, "center", 3, ms->circle.center)))
    return st;
  for (int k = 0; k < 3; k++) {
    char field[16];
    snprintf(field, sizeof field, "center[%d]", k);
    if ((st = fmb_yaml_bound(y, tl, w, field, ms->circle.center[k], FMB_BOUND_LENGTH, "m")))
      return st;
  }
  if ((st = opt_range(y, p, w, "radius", 0, FMB_BOUND_LENGTH, "m", &ms->circle.radius, NULL)) ||
      (st = positive(y, p, w, "radius", ms->circle.radius)) ||
      (st = read_circle_phi(y, p, line, w, ms)))
    return st;
  char body[FMB_NAME_MAX];
  if ((st = fmb_yaml_require(y, p, line, w, "task_body", &n, &tl)) ||
      (st = fmb_yaml_string(y, n, tl, w, "task_body", body, sizeof body)) ||
      (st = resolve_task_body(y, sc, body, tl, ms)))
    return st;
  struct fy_node *ik = fmb_yaml_get(p, "ik", &tl);
  if (ik && (st = read_ik(y, ik, tl, w, ms)))
    return st;
  /* one inverse kinematics solve per sample along the motion */
  double samples = ms->t_move / ms->ik_sample_dt;
  if (!(samples <= 1e6))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, ik ? tl : line, w,
                         "the motion of %.6g s sampled every %.6g s (ik.sample_dt) takes %.3g "
                         "inverse kinematics solves: at most 1e6 (a larger sample_dt)",
                         ms->t_move, ms->ik_sample_dt, samples);
  return FMB_OK;
}

static fmb_status read_plan(const fmb_yaml *y, const fmb_scenario *sc, struct fy_node *p, int line,
                            fmb_mission *ms) {
  const char *w = "mission.plan";
  fmb_status st;
  int k;
  static const char *const types[] = {"joint", "circle", NULL};
  static const char *const profiles[] = {"cubic", "quintic", NULL};
  if ((st = fmb_yaml_map(y, p, line, "mission", "plan")))
    return st;
  line = fmb_yaml_line(p, line);
  if ((st = fmb_yaml_check_keys(y, p, line, w, plan_keys)))
    return st;
  struct fy_node *n;
  int tl;
  if ((st = fmb_yaml_require(y, p, line, w, "type", &n, &tl)))
    return st;
  k = 0;
  if ((st = choice(y, p, w, "type", types, &k)))
    return st;
  ms->plan = k ? FMB_PLAN_CIRCLE : FMB_PLAN_JOINT;
  k = 0;
  if ((st = choice(y, p, w, "profile", profiles, &k)))
    return st;
  ms->profile = k ? FMB_PROFILE_QUINTIC : FMB_PROFILE_CUBIC;
  if ((st = fmb_yaml_require(y, p, line, w, "duration", &n, &tl)) ||
      (st = fmb_yaml_number(y, n, tl, w, "duration", &ms->t_move)))
    return st;
  if (!(ms->t_move > 0))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, tl, w, "duration must be > 0, got %.17g", ms->t_move);
  /* the profile's rates and accelerations divide by the duration and its square */
  if (!(ms->t_move >= 1e-6 && ms->t_move <= FMB_BOUND_TIME))
    return fmb_yaml_fail(y, FMB_ERR_INPUT, tl, w,
                         "duration = %.6g s is out of its range [1e-06, %g] s (the profile's "
                         "accelerations divide by its square)",
                         ms->t_move, FMB_BOUND_TIME);
  return ms->plan == FMB_PLAN_JOINT ? read_joint_plan(y, p, line, w, ms)
                                    : read_circle_plan(y, sc, p, line, w, ms);
}

/* A section mission.<field> with a mode: a mapping of the allowed keys whose "mode" is one of
 * modes (*k its index); *line becomes the section's line. */
static fmb_status mode_section(const fmb_yaml *y, struct fy_node *n, int *line, const char *field,
                               const char *const *keys, const char *const *modes, int *k) {
  char w[32];
  snprintf(w, sizeof w, "mission.%s", field);
  fmb_status st = fmb_yaml_map(y, n, *line, "mission", field);
  if (st)
    return st;
  *line = fmb_yaml_line(n, *line);
  if ((st = fmb_yaml_check_keys(y, n, *line, w, keys)))
    return st;
  return choice(y, n, w, "mode", modes, k);
}

static fmb_status read_control(const fmb_yaml *y, struct fy_node *c, int line, fmb_mission *ms) {
  const char *w = "mission.control";
  static const char *const modes[] = {"prescribed", "computed_torque", NULL};
  fmb_status st;
  int k = 0, has_rate, has_period;
  double rate = 0, period = 0;
  if ((st = mode_section(y, c, &line, "control", control_keys, modes, &k)))
    return st;
  ms->control = k ? FMB_CONTROL_COMPUTED_TORQUE : FMB_CONTROL_PRESCRIBED;
  /* the control period is a whole number of steps: within [1e-9, 1e6] s */
  if ((st = opt_range(y, c, w, "rate_hz", 1e-6, 1e9, "Hz", &rate, &has_rate)) ||
      (st = opt_range(y, c, w, "period", 1e-9, 1e6, "s", &period, &has_period)))
    return st;
  if (has_rate && has_period)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, w, "give rate_hz or period, not both");
  if (has_rate)
    ms->control_dt = 1.0 / rate;
  if (has_period)
    ms->control_dt = period;
  if ((st = per_joint(y, c, w, "kp", ms->n_joints, ms->kp, 0, FMB_BOUND_GAIN)) ||
      (st = per_joint(y, c, w, "kd", ms->n_joints, ms->kd, 0, FMB_BOUND_GAIN)) ||
      (st = per_joint(y, c, w, "torque_limit", ms->n_joints, ms->tau_max, 1, FMB_BOUND_LOAD)))
    return st;
  return FMB_OK;
}

static fmb_status read_base(const fmb_yaml *y, struct fy_node *b, int line, fmb_mission *ms) {
  const char *w = "mission.base";
  static const char *const modes[] = {"free", "attitude_hold", NULL};
  fmb_status st;
  int k = 0;
  if ((st = mode_section(y, b, &line, "base", base_keys, modes, &k)))
    return st;
  ms->base = k ? FMB_BASE_ATTITUDE_HOLD : FMB_BASE_FREE;
  fmb_attitude_hold *g = &ms->base_gains;
  if ((st = opt_range(y, b, w, "kp", 0, FMB_BOUND_GAIN, "", &g->kp, NULL)) ||
      (st = opt_range(y, b, w, "kd", 0, FMB_BOUND_GAIN, "", &g->kd, NULL)) ||
      (st = opt_range(y, b, w, "torque_limit", 0, FMB_BOUND_LOAD, "N m", &g->torque_max, NULL)) ||
      (st = positive(y, b, w, "torque_limit", g->torque_max)))
    return st;
  return FMB_OK;
}

static fmb_status read_mission(const fmb_yaml *y, const fmb_scenario *sc, struct fy_node *root,
                               fmb_mission *ms) {
  const fmb_model *m = sc->model;
  int line;
  struct fy_node *mn = fmb_yaml_get(root, "mission", &line), *n;
  fmb_status st;
  if (!mn)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, 0, "", "the scenario has no mission: section");
  if ((st = fmb_yaml_map(y, mn, line, "", "mission")))
    return st;
  line = fmb_yaml_line(mn, line);
  if ((st = fmb_yaml_check_keys(y, mn, line, "mission", mission_keys)))
    return st;
  int kl;
  if ((n = fmb_yaml_get(mn, "joints", &kl)) &&
      (st = coord_list(y, m, n, kl, "mission", "joints", &ms->n_joints, ms->joint_iy)))
    return st;
  if (ms->n_joints < 1)
    return fmb_yaml_fail(
        y, FMB_ERR_INPUT, line, "mission",
        "no joints: model %s has no theta1..theta7, list them in joints:", fmb_model_name(m));
  for (int k = 0; k < ms->n_joints; k++)
    if (fmb_model_hinge_type(m,
                             fmb_model_find_hinge(m, fmb_model_coord_name(m, ms->joint_iy[k]))) !=
        FMB_HINGE_REVOLUTE)
      return fmb_yaml_fail(
          y, FMB_ERR_INPUT, kl, "mission",
          "joints[%d] (%s) is not a revolute hinge (a mission's arm joints are revolute)", k,
          fmb_model_coord_name(m, ms->joint_iy[k]));
  if ((n = fmb_yaml_get(mn, "hold", &kl))) {
    if ((st = coord_list(y, m, n, kl, "mission", "hold", &ms->n_hold, ms->hold_iy)))
      return st;
  } else if (default_hold(m, ms) > FMB_MISSION_MAX_JOINTS) { /* for a custom joint list */
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "mission",
                         "model %s has more than %d revolute or prismatic coordinates besides the "
                         "joints, all held by default: list the ones to hold in hold: (at most %d)",
                         fmb_model_name(m), FMB_MISSION_MAX_JOINTS, FMB_MISSION_MAX_JOINTS);
  }
  for (int k = 0; k < ms->n_hold; k++)
    for (int j = 0; j < ms->n_joints; j++)
      if (ms->hold_iy[k] == ms->joint_iy[j])
        return fmb_yaml_fail(y, FMB_ERR_INPUT, kl, "mission", "hold: %s is a joint of the plan",
                             fmb_model_coord_name(m, ms->hold_iy[k]));
  if ((st = fmb_yaml_require(y, mn, line, "mission", "plan", &n, &kl)) ||
      (st = read_plan(y, sc, n, kl, ms)))
    return st;
  if ((n = fmb_yaml_get(mn, "control", &kl)) && (st = read_control(y, n, kl, ms)))
    return st;
  if ((n = fmb_yaml_get(mn, "lock_after_motion", &kl)) &&
      (st = fmb_yaml_bool(y, n, kl, "mission", "lock_after_motion", &ms->lock_after_motion)))
    return st;
  if ((n = fmb_yaml_get(mn, "base", &kl)) && (st = read_base(y, n, kl, ms)))
    return st;
  if (ms->plan == FMB_PLAN_JOINT && ms->task_body < 0) {
    /* tracking is reported for the end-effector body's frame */
    ms->task_body =
        ms->joint_iy[ms->n_joints - 1] >= 0
            ? fmb_model_find_hinge(m, fmb_model_coord_name(m, ms->joint_iy[ms->n_joints - 1]))
            : 0;
  }
  return FMB_OK;
}

fmb_status fmb_mission_load(const fmb_scenario *sc, fmb_mission *ms, fmb_error *err) {
  fmb_error local;
  if (!err)
    err = &local;
  fmb_error_clear(err);
  fmb_yaml y = {sc->file, err, NULL, NULL, NULL};
  mission_defaults(sc, ms);
  if (!fmb_scenario_has_mission(sc))
    return fmb_yaml_fail(&y, FMB_ERR_INPUT, 0, "", "the scenario has no mission: section");
  struct fy_node *root;
  fmb_status st = fmb_yaml_open(&y, sc->file, err, &root);
  if (st)
    return st;
  st = read_mission(&y, sc, root, ms);
  fmb_yaml_close(&y);
  return st;
}
