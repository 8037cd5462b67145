/* The actuators of a model (docs/file_formats.md "actuators", docs/gnc.md "Actuators"): the
 * model file's actuators: section on the field-table walker, and fmb_model_spec_add_wheel, which
 * puts a reaction wheel into a spec as what it is mechanically, a rotor body on a revolute hinge
 * of its body, so that every computational path has it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "io/actuators_file.h"
#include "io/yaml_fields.h"
#include "io/yaml_read.h"
#include "util/bounds.h"
#include "util/errors.h"

/* grow an array of *n elements of size bytes by one zeroed element; NULL when out of memory */
static void *grow(void **arr, int *n, size_t size) {
  void *p = realloc(*arr, size * (size_t)(*n + 1));
  if (!p)
    return NULL;
  *arr = p;
  memset((char *)p + size * (size_t)*n, 0, size);
  return (char *)p + size * (size_t)(*n)++;
}

fmb_status fmb_model_spec_add_wheel(fmb_model_spec *spec, const fmb_actuator_spec *w,
                                    fmb_error *err) {
  double n = sqrt(w->axis[0] * w->axis[0] + w->axis[1] * w->axis[1] + w->axis[2] * w->axis[2]);
  if (!(n > 0) || !isfinite(n))
    return fmb_errorf(err, FMB_ERR_INPUT, spec->file, w->line, w->name,
                      "the axis of wheel '%s' must be a finite vector of non-zero length", w->name);
  fmb_actuator_spec a = *w;
  a.type = FMB_ACTUATOR_WHEEL;
  for (int r = 0; r < 3; r++)
    a.axis[r] = w->axis[r] / n;
  if (a.inertia_transverse == 0)
    a.inertia_transverse = 0.5 * a.inertia; /* a thin disc: m r^2 / 4 about a diameter */
  snprintf(a.hinge, sizeof a.hinge, "%s", w->name);
  fmb_body_spec *b = grow((void **)&spec->bodies, &spec->n_bodies, sizeof *b);
  fmb_hinge_spec *h = b ? grow((void **)&spec->hinges, &spec->n_hinges, sizeof *h) : NULL;
  fmb_actuator_spec *as =
      h ? grow((void **)&spec->actuators, &spec->n_actuators, sizeof *as) : NULL;
  if (!as)
    return fmb_errorf(err, FMB_ERR_NOMEM, spec->file, w->line, w->name, "out of memory");
  *as = a;
  /* the rotor: its centroid at the hinge, inertia J a a^T + J_t (E - a a^T) in its frame (the
   * body's at q = 0), rotationally symmetric about a so that its spin leaves it unchanged */
  snprintf(b->name, sizeof b->name, "%s", w->name);
  b->mass = w->mass;
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      b->inertia[3 * r + c] = (a.inertia - a.inertia_transverse) * a.axis[r] * a.axis[c] +
                              (r == c) * a.inertia_transverse;
  b->line = b->mass_line = b->inertia_line = w->line;
  snprintf(h->name, sizeof h->name, "%s", w->name);
  h->type = FMB_HINGE_REVOLUTE;
  snprintf(h->parent, sizeof h->parent, "%s", w->body);
  snprintf(h->child, sizeof h->child, "%s", w->name);
  h->D0[0] = h->D0[4] = h->D0[8] = 1.0;
  memcpy(h->p, w->pos, sizeof h->p);
  memcpy(h->axis, a.axis, sizeof h->axis);
  snprintf(h->coord[0], sizeof h->coord[0], "%s", w->name);
  h->line = h->axis_line = w->line;
  return FMB_OK;
}

/* ------------------------------------------------------------------------------------------
 * The model file's actuators: section
 * ---------------------------------------------------------------------------------------- */

static const fmbi_field actuators_fields[] = {
    FMB_SECTION("wheels", "reaction wheels: rotor bodies on revolute hinges of their bodies"),
    FMB_SECTION("motors", "joint motors: geared, their rotors' inertia reflected"),
    FMB_SECTION("thrusters", "thrusters: body-fixed forces, on-off by pulse-width modulation"),
    FMB_FIELDS_END};

static const fmbi_field thruster_fields[] = {
    FMB_STRING(fmb_actuator_spec, "name", name, FMB_FIELD_REQUIRED, "the thruster's name"),
    FMB_STRING(fmb_actuator_spec, "body", body, FMB_FIELD_REQUIRED, "the body it sits on"),
    FMB_VEC(fmb_actuator_spec, "pos", pos, 0, 3, FMB_BOUND_LENGTH, "m",
            "where its force acts, in the body frame"),
    FMB_VEC(fmb_actuator_spec, "direction", axis, FMB_FIELD_REQUIRED, 3, FMB_BOUND_LENGTH, "-",
            "its force's direction in the body frame (normalized)"),
    FMB_NUMBER(fmb_actuator_spec, "force", force, FMB_FIELD_REQUIRED | FMB_FIELD_POSITIVE,
               FMB_BOUND_LOAD, "N", "its thrust when on"),
    FMB_NUMBER(fmb_actuator_spec, "min_impulse", min_impulse, FMB_FIELD_NONNEG, FMB_BOUND_LOAD,
               "N s", "the minimum impulse bit: a shorter pulse is not fired (default 0)"),
    FMB_NUMBER(fmb_actuator_spec, "pwm_period", pwm_period, FMB_FIELD_NONNEG, FMB_BOUND_TIME, "s",
               "the PWM period: on for duty x period at its start (default 0: proportional)"),
    FMB_NUMBER(fmb_actuator_spec, "isp", isp, FMB_FIELD_NONNEG, FMB_BOUND_TIME, "s",
               "specific impulse, for the propellant used (default 0: not counted)"),
    FMB_FIELDS_END};

static const fmbi_field motor_fields[] = {
    FMB_STRING(fmb_actuator_spec, "name", name, FMB_FIELD_REQUIRED, "the motor's name"),
    FMB_STRING(fmb_actuator_spec, "joint", hinge, FMB_FIELD_REQUIRED,
               "the revolute hinge it drives (its name or coordinate)"),
    FMB_NUMBER(fmb_actuator_spec, "gear", gear, FMB_FIELD_POSITIVE, 1e6, "-",
               "the gear ratio N, rotor speed / joint speed (default 1)"),
    FMB_NUMBER(fmb_actuator_spec, "rotor_inertia", rotor_inertia, FMB_FIELD_NONNEG,
               FMB_BOUND_INERTIA, "kg m^2",
               "its rotor's axial inertia J_r: N^2 J_r joins the joint's"),
    FMB_NUMBER(fmb_actuator_spec, "torque_max", torque_max, FMB_FIELD_NONNEG, FMB_BOUND_LOAD, "N m",
               "largest joint torque, the command clipped to it (default 0: none)"),
    FMB_NUMBER(fmb_actuator_spec, "speed_max", speed_max, FMB_FIELD_NONNEG, FMB_BOUND_RATE, "rad/s",
               "largest joint speed: the torque driving beyond it tapers to 0 over its last 1 % "
               "(default 0: none)"),
    FMB_NUMBER(fmb_actuator_spec, "viscous", viscous, FMB_FIELD_NONNEG, FMB_BOUND_GAIN, "N m s/rad",
               "viscous friction c at the joint: -c q'"),
    FMB_NUMBER(fmb_actuator_spec, "coulomb", coulomb, FMB_FIELD_NONNEG, FMB_BOUND_LOAD, "N m",
               "Coulomb friction T_c at the joint: -T_c tanh(q' / coulomb_band)"),
    FMB_NUMBER(fmb_actuator_spec, "coulomb_band", coulomb_band, FMB_FIELD_POSITIVE, FMB_BOUND_RATE,
               "rad/s", "the speed band of the Coulomb smoothing (default 0.1)"),
    FMB_FIELDS_END};

static const fmbi_field wheel_fields[] = {
    FMB_STRING(fmb_actuator_spec, "name", name, FMB_FIELD_REQUIRED,
               "the wheel's name: its rotor body, hinge and coordinate (rate: its speed)"),
    FMB_STRING(fmb_actuator_spec, "body", body, FMB_FIELD_REQUIRED, "the body it sits on"),
    FMB_VEC(fmb_actuator_spec, "pos", pos, 0, 3, FMB_BOUND_LENGTH, "m",
            "its centre in the body frame"),
    FMB_VEC(fmb_actuator_spec, "axis", axis, FMB_FIELD_REQUIRED, 3, FMB_BOUND_LENGTH, "-",
            "its spin axis in the body frame (normalized)"),
    FMB_NUMBER(fmb_actuator_spec, "inertia", inertia, FMB_FIELD_REQUIRED | FMB_FIELD_POSITIVE,
               FMB_BOUND_INERTIA, "kg m^2", "the rotor's axial inertia"),
    FMB_NUMBER(fmb_actuator_spec, "inertia_transverse", inertia_transverse, FMB_FIELD_NONNEG,
               FMB_BOUND_INERTIA, "kg m^2",
               "about a diameter (default: a thin disc's, inertia / 2)"),
    FMB_NUMBER(fmb_actuator_spec, "mass", mass, FMB_FIELD_REQUIRED | FMB_FIELD_POSITIVE,
               FMB_BOUND_MASS, "kg", "the rotor's mass"),
    FMB_NUMBER(fmb_actuator_spec, "torque_max", torque_max, FMB_FIELD_NONNEG, FMB_BOUND_LOAD, "N m",
               "largest motor torque, the command clipped to it (default 0: none)"),
    FMB_NUMBER(fmb_actuator_spec, "speed_max", speed_max, FMB_FIELD_NONNEG, FMB_BOUND_RATE, "rad/s",
               "largest speed: the torque driving beyond it tapers to 0 over its last 1 % (default "
               "0: none)"),
    FMB_NUMBER(fmb_actuator_spec, "viscous", viscous, FMB_FIELD_NONNEG, FMB_BOUND_GAIN, "N m s/rad",
               "viscous friction c: -c w"),
    FMB_NUMBER(fmb_actuator_spec, "coulomb", coulomb, FMB_FIELD_NONNEG, FMB_BOUND_LOAD, "N m",
               "Coulomb friction T_c: -T_c tanh(w / coulomb_band)"),
    FMB_NUMBER(fmb_actuator_spec, "coulomb_band", coulomb_band, FMB_FIELD_POSITIVE, FMB_BOUND_RATE,
               "rad/s", "the speed band of the Coulomb smoothing (default 0.1)"),
    FMB_FIELDS_END};

const fmbi_field *const *fmbi_actuators_tables(void) {
  static const fmbi_field *const tables[] = {actuators_fields, wheel_fields, motor_fields,
                                             thruster_fields, NULL};
  return tables;
}

/* actuators.motors and .thrusters: each an actuator on a joint or a body of the model (the
 * compiler finds it) */
static fmb_status read_list(const fmbi_yaml *y, struct fy_node *sec, fmb_model_spec *spec,
                            const char *key, fmb_actuator_type type) {
  int line = 0, count = 0;
  struct fy_node *seq = fmbi_yaml_get(sec, key, &line);
  if (!seq)
    return FMB_OK;
  fmb_status st = fmbi_yaml_seq(y, seq, line, "actuators", key, &count);
  for (int i = 0; st == FMB_OK && i < count; i++) {
    struct fy_node *item = fmbi_yaml_item(seq, i);
    int iline = fmbi_yaml_line(item, line);
    char where[64];
    snprintf(where, sizeof where, "actuators.%s[%d]", key, i);
    fmb_actuator_spec a = {.type = type, .gear = 1, .coulomb_band = 0.1};
    int motor = type == FMB_ACTUATOR_MOTOR;
    if ((st = fmbi_yaml_map(y, item, iline, where, motor ? "a motor" : "a thruster")) ||
        (st = fmbi_fields_read(y, item, iline, where, motor ? motor_fields : thruster_fields, &a)))
      return st;
    a.line = iline;
    fmb_actuator_spec *as = grow((void **)&spec->actuators, &spec->n_actuators, sizeof *as);
    if (!as)
      return fmbi_yaml_fail(y, FMB_ERR_NOMEM, iline, where, "out of memory");
    *as = a;
  }
  return st;
}

fmb_status fmbi_actuators_read(const fmbi_yaml *y, struct fy_node *root, fmb_model_spec *spec) {
  int line = 0, wline = 0, count = 0;
  struct fy_node *sec = fmbi_yaml_get(root, "actuators", &line), *seq;
  if (!sec)
    return FMB_OK;
  fmb_status st;
  if ((st = fmbi_yaml_map(y, sec, line, "", "actuators")) ||
      (st = fmbi_fields_check_keys(y, sec, line, "actuators", actuators_fields)))
    return st;
  if ((st = read_list(y, sec, spec, "motors", FMB_ACTUATOR_MOTOR)) ||
      (st = read_list(y, sec, spec, "thrusters", FMB_ACTUATOR_THRUSTER)))
    return st;
  if (!(seq = fmbi_yaml_get(sec, "wheels", &wline)))
    return FMB_OK;
  if ((st = fmbi_yaml_seq(y, seq, wline, "actuators", "wheels", &count)))
    return st;
  for (int i = 0; i < count; i++) {
    struct fy_node *item = fmbi_yaml_item(seq, i);
    int iline = fmbi_yaml_line(item, wline);
    char where[64];
    snprintf(where, sizeof where, "actuators.wheels[%d]", i);
    fmb_actuator_spec w = {.coulomb_band = 0.1};
    if ((st = fmbi_yaml_map(y, item, iline, where, "a wheel")) ||
        (st = fmbi_fields_read(y, item, iline, where, wheel_fields, &w)))
      return st;
    w.line = iline;
    if ((st = fmb_model_spec_add_wheel(spec, &w, y->err)))
      return st;
  }
  return FMB_OK;
}

/* ------------------------------------------------------------------------------------------
 * The scenario's actuators: section
 * ---------------------------------------------------------------------------------------- */

static const char *actuator_next(int i, void *user) {
  const fmb_model *m = user;
  return fmb_model_actuator_name(m, i);
}

fmb_status fmbi_scenario_read_actuators(const fmbi_yaml *y, struct fy_node *root,
                                        fmb_scenario *sc) {
  int line = 0;
  struct fy_node *map = fmbi_yaml_get(root, "actuators", &line);
  if (!map)
    return FMB_OK;
  const fmb_model *m = sc->model;
  fmb_status st = fmbi_yaml_map(y, map, line, "", "actuators");
  if (st)
    return st;
  int na = fmb_model_nact(m);
  if (!(sc->act_command = calloc((size_t)(na > 0 ? na : 1), sizeof *sc->act_command)))
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, "actuators", "out of memory");
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *k = fy_node_pair_key(p), *v = fy_node_pair_value(p);
    int kline = fmbi_yaml_line(k, line);
    char key[FMB_NAME_MAX], where[FMB_NAME_MAX + 16];
    if ((st = fmbi_yaml_string(y, k, kline, "actuators", "key", key, sizeof key)))
      return st;
    snprintf(where, sizeof where, "actuators.%s", key);
    int a = fmb_model_find_actuator(m, key);
    if (a < 0) {
      const char *close = fmb_suggest(key, actuator_next, (void *)m);
      return fmbi_yaml_fail(y, FMB_ERR_INPUT, kline, "actuators",
                            "'%s' is not an actuator of model %s%s%s%s", key, fmb_model_name(m),
                            close ? " (did you mean '" : " (it has none of that name",
                            close ? close : "", close ? "'?)" : ")");
    }
    if ((st = fmbi_yaml_number_bounded(y, v, fmbi_yaml_line(v, kline), where, "command",
                                       FMB_BOUND_LOAD, "N m", &sc->act_command[a])))
      return st;
  }
  return FMB_OK;
}
