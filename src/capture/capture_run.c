/* The capture run, a client of the run core: the pre-impact scene under joint control with
 * contact forces between the gripper and the target's grasp feature, the capture event when
 * the gripper frame enters the capture box of the grasp (nozzle) frame, the switch to the
 * compounded system (capture.c), and the post-impact motion, written as one CSV. A clearance
 * monitor follows the least distance between two groups of bodies (arm links and target
 * wings) along the run.
 *
 * Everything is allocated at setup, except at the capture event itself: the post-impact
 * model is compiled there, once, because its weld comes from the relative pose at capture. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capture/capture_internal.h"
#include "engine/model_internal.h"
#include "io/input_files.h"
#include "run/columns.h"
#include "run/run_core.h"
#include "run/summary_json.h"
#include "util/errors.h"
#include "util/vec3.h"

/* column kinds: those of every run (run/columns.h), then the capture run's own */
enum {
  C_TY = FMB_COL_STANDARD_END, /* target free-hinge position after capture (idx 0-6) */
  C_TYD,                       /* its rate (idx 0-5) */
  C_TEUL,                      /* its Euler angles, for a quaternion hinge (idx 0-2) */
  C_PHASE,
  C_DEPTH,
  C_FORCE,
  C_CLEAR,
  C_LOSS
};

typedef struct capture_run {
  const fmb_capture_scenario *sc;
  fmb_capture_run_report *rep;
  fmbi_capture_phase c;
  int tb, gb, comp; /* target and gripper bodies (pre), the composite (post) */
  fmb_model_spec *pspec;
  fmb_model *post;
  fmb_data *dpost;
  double Rw[9], pw[3]; /* the target frame in the composite's after capture */
  double last_euler[3];
  int capture_now;
  double off[3], ang; /* gripper in the grasp frame */
  /* the capture's columns at the sample */
  double depth, force, clear, loss;
  int phase;
  double tq[7], tqd[6], teul[3]; /* target free-hinge state after capture */
  double last_quat[4];           /* the target's quaternion (quaternion hinge) at the last sample */
  /* tip deflections of the flexible bodies with a tip (summary): the bodies by name, their
   * index in the model in use, max |tip| up to the capture and after it */
  int n_tips;
  char tip_body[CAP_MAX_TIPS][FMB_NAME_MAX], tip_column[CAP_MAX_TIPS][FMB_NAME_MAX];
  int tipb[CAP_MAX_TIPS];
  double tip_max[CAP_MAX_TIPS], tip_residual[CAP_MAX_TIPS];
} capture_run;

/* The bodies with a tip in the pre-impact model: names, columns and indices. */
static void tips_setup(capture_run *x, const fmb_model *m) {
  for (int b = 0; b < fmb_model_nbody(m) && x->n_tips < CAP_MAX_TIPS; b++)
    if (fmb_model_body_has_tip(m, b)) {
      fmbi_copy_bounded(x->tip_body[x->n_tips], FMB_NAME_MAX, fmb_model_body_name(m, b));
      fmbi_tip_column_name(m, b, x->tip_column[x->n_tips], FMB_NAME_MAX);
      x->tipb[x->n_tips] = b;
      x->tip_residual[x->n_tips++] = NAN; /* no post-capture motion until the capture */
    }
}

/* The same bodies in the post-impact model (found by name: the weld renumbers them). */
static void tips_switch(capture_run *x) {
  for (int i = 0; i < x->n_tips; i++) {
    x->tipb[i] = fmb_model_find_body(x->post, x->tip_body[i]);
    x->tip_residual[i] = 0;
  }
}

/* |tip deflection| at the sample into the max (t <= t_capture: approach, contact and the
 * capture instant, whose deflection the impulsive map leaves unchanged) or into the residual
 * (t > t_capture, the compounded system's vibration), as a mission splits at its lock. */
static void tips_sample(capture_run *x) {
  for (int i = 0; i < x->n_tips; i++) {
    double v = fabs(fmb_data_tip_deflection(x->c.m, x->c.d, x->tipb[i]));
    if (x->c.post)
      x->tip_residual[i] = fmax(x->tip_residual[i], v);
    else
      x->tip_max[i] = fmax(x->tip_max[i], v);
  }
}

static fmb_status capture_setup(fmbi_run *r, void *user, fmb_error *err) {
  (void)err;
  capture_run *x = user;
  x->c.sc = x->sc;
  x->c.m = fmbi_run_model(r);
  x->c.d = fmbi_run_data(r);
  fmbi_capture_phase_setup(&x->c, NULL, NULL, -1);
  fmb_data_set_input(x->c.d, fmbi_capture_inputs, &x->c);
  x->rep->clearance_min = INFINITY;
  x->rep->t_first_warning = NAN;
  tips_setup(x, x->c.m);
  return FMB_OK;
}

/* The run's integrator; a step that failed in the contact law reports the contact's error. */
static fmb_status capture_advance(fmbi_run *r, double t_next, void *user, fmb_error *err) {
  capture_run *x = user;
  fmb_status st = fmbi_run_integrate_to(r, t_next, err);
  if (st != FMB_OK && x->c.contact_fail)
    *err = x->c.contact_err;
  return st;
}

/* Contact state at the sample (the kinematics of the data are current). */
static void contact_state(capture_run *x, long k, double dt) {
  const fmb_capture_scenario *sc = x->sc;
  fmb_capture_run_report *rep = x->rep;
  x->depth = 0, x->force = 0;
  for (int p = 0; p < sc->n_pairs && !x->c.post; p++) {
    fmb_contact_result cr;
    fmb_error e2;
    if (fmb_contact_pair_eval(x->c.m, x->c.d, &x->c.pairs[p], &sc->ccd, NULL, &cr, &e2) == FMB_OK &&
        cr.prox.intersecting) {
      x->depth = fmax(x->depth, -cr.prox.distance);
      x->force += cr.fn;
      if (!rep->contact)
        rep->contact = 1, rep->t_contact = x->c.d->t;
    }
  }
  rep->max_depth = fmax(rep->max_depth, x->depth);
  rep->max_force = fmax(rep->max_force, x->force);
  if (k > 0 && !x->c.post)
    rep->contact_impulse += x->force * dt;
}

/* The clearance monitor at the sample. */
static void clearance_state(capture_run *x) {
  const fmb_capture_scenario *sc = x->sc;
  fmb_capture_run_report *rep = x->rep;
  int which;
  x->clear = sc->n_clear ? fmbi_capture_clearance(&x->c, &which) : NAN;
  if (sc->n_clear && x->clear < rep->clearance_min) {
    rep->clearance_min = x->clear, rep->t_clearance_min = x->c.d->t;
    int a = sc->clear[which][0], b = sc->clear[which][1];
    snprintf(rep->clearance_pair, sizeof rep->clearance_pair, "%s-%s", sc->shapes[a].name,
             sc->shapes[b].name);
  }
  if (sc->n_clear && x->clear < sc->warn_distance) {
    if (!rep->clearance_warnings)
      rep->t_first_warning = x->c.d->t;
    rep->clearance_warnings++;
  }
}

/* The target's free-hinge columns after capture, continuous with the last sample's. */
static void target_state(capture_run *x) {
  fmbi_capture_target_state(&x->c, x->comp, x->Rw, x->pw, x->sc->model, x->tb, x->last_euler,
                            x->last_quat, x->tq, x->tqd, x->teul);
  if (x->sc->model->hinge[x->tb].attitude == FMB_ATTITUDE_QUATERNION)
    memcpy(x->last_quat, x->tq + 3, sizeof x->last_quat);
}

/* Every sample: contact, clearance, the phase, the target's state, the capture check (the
 * sample of the capture is always a row). */
static fmb_status capture_after(fmbi_run *r, long k, int *row, void *user, fmb_error *err) {
  (void)err;
  capture_run *x = user;
  const fmb_capture_scenario *sc = x->sc;
  contact_state(x, k, fmbi_run_dt(r));
  clearance_state(x);
  tips_sample(x);
  x->phase = x->c.post ? 2 : (x->depth > 0 ? 1 : 0);
  if (x->c.post) {
    target_state(x);
  } else {
    const fmbi_hinge *th = &sc->model->hinge[x->tb];
    const double *q = x->c.d->state + th->qoff + 3;
    if (th->attitude == FMB_ATTITUDE_QUATERNION) {
      double A[9];
      fmb_quat_to_matrix(q, A);
      fmb_matrix_to_euler_xyz(A, x->last_euler);
      memcpy(x->last_quat, q, sizeof x->last_quat);
    } else {
      v3_copy(x->last_euler, q);
    }
  }
  x->capture_now = 0;
  if (!x->c.post) {
    fmbi_capture_grip_in_grasp(&x->c, x->gb, x->tb, NULL, NULL, x->off, &x->ang);
    x->capture_now = fabs(x->off[0]) <= sc->box[0] && fabs(x->off[1]) <= sc->box[1] &&
                     fabs(x->off[2]) <= sc->box[2] && x->ang <= sc->max_angle;
  }
  *row |= x->capture_now;
  return FMB_OK;
}

/* The post-impact model: weld, compile, data; the target frame in the composite's. */
static fmb_status build_post(capture_run *x, const fmbi_run *r, fmb_error *err) {
  const fmb_capture_scenario *sc = x->sc;
  if (!(x->pspec = fmb_capture_weld_spec(sc->spec, sc->model, x->c.d, sc->target_body,
                                         sc->gripper_body, sc->grip_pos, err)) ||
      !(x->post = fmb_model_compile(x->pspec, err)) ||
      !(x->dpost = fmb_data_create(x->post, fmbi_run_path_options(r), err)))
    return err->status;
  for (int h = 0; h < x->pspec->n_hinges; h++)
    if (!strcmp(x->pspec->hinges[h].child, sc->target_body)) {
      double Da[3];
      memcpy(x->Rw, x->pspec->hinges[h].D0, sizeof x->Rw);
      m3_mulv(Da, x->Rw, x->pspec->hinges[h].a);
      v3_add(x->pw, x->pspec->hinges[h].p, Da);
    }
  return FMB_OK;
}

/* The capture event: the compounded system takes over with the state mapped by the
 * impulsive constraint (capture.c); the first post-impact row follows at the same time. */
static fmb_status capture_event(fmbi_run *r, long k, int *row, void *user, fmb_error *err) {
  (void)k;
  capture_run *x = user;
  const fmb_capture_scenario *sc = x->sc;
  fmb_capture_run_report *rep = x->rep;
  if (!x->capture_now)
    return FMB_OK;
  rep->captured = 1;
  rep->t_capture = x->c.d->t;
  v3_copy(rep->capture_offset, x->off);
  rep->capture_angle = x->ang;
  fmb_status st = build_post(x, r, err);
  if (st == FMB_OK)
    st = fmb_capture_map_state(sc->model, x->c.d, x->post, x->dpost, sc->target_body,
                               sc->gripper_body, &rep->capture, err);
  if (st != FMB_OK)
    return st;
  x->loss = rep->capture.energy_lost;
  fmbi_run_energy_removed(r, x->loss);
  rep->n_post =
      x->post->ny < FMB_CAPTURE_MAX_REPORT_COORDS ? x->post->ny : FMB_CAPTURE_MAX_REPORT_COORDS;
  for (int i = 0; i < rep->n_post; i++) {
    fmbi_copy_bounded(rep->post_names[i], FMB_NAME_MAX, x->post->coord_name[i]);
    rep->post_rates[i] = x->dpost->state[x->post->nq + i];
  }
  x->c.m = x->post, x->c.d = x->dpost, x->c.post = 1;
  x->comp = fmb_model_find_body(x->post, sc->gripper_body);
  tips_switch(x);
  fmbi_capture_phase_setup(&x->c, x->Rw, x->pw, x->comp);
  fmb_data_set_input(x->dpost, fmbi_capture_inputs, &x->c);
  if ((st = fmbi_run_switch_model(r, x->post, x->dpost, err)) != FMB_OK)
    return st;
  x->phase = 2, x->depth = 0, x->force = 0;
  target_state(x);
  *row = 1;
  return FMB_OK;
}

/* After capture the target's free-hinge columns (the scene's names) are the composite's. */
static int capture_column(const fmbi_run *r, const char *nm, fmbi_run_col *col, void *user) {
  (void)r;
  const capture_run *x = user;
  const fmb_model *pre = x->sc->model;
  const fmbi_hinge *th = &pre->hinge[x->tb];
  for (int k = 0; k < th->npos; k++)
    if (!strcmp(nm, pre->state_name[th->qoff + k]))
      return col->kind = C_TY, col->idx = k, 1;
  for (int k = 0; k < 6; k++)
    if (!strcmp(nm, pre->state_name[pre->nq + th->yoff + k]))
      return col->kind = C_TYD, col->idx = k, 1;
  for (int k = 0; th->attitude == FMB_ATTITUDE_QUATERNION && k < 3; k++)
    if (!strcmp(nm, pre->coord_name[th->yoff + 3 + k]))
      return col->kind = C_TEUL, col->idx = k, 1;
  static const struct {
    const char *n;
    int k;
  } own[] = {{"phase", C_PHASE},
             {"contact_depth", C_DEPTH},
             {"contact_force", C_FORCE},
             {"clearance_min", C_CLEAR},
             {"energy_capture_loss", C_LOSS}};
  for (size_t k = 0; k < sizeof own / sizeof own[0]; k++)
    if (!strcmp(nm, own[k].n))
      return col->kind = own[k].k, col->idx = 0, 1;
  return 0;
}

/* The joint controller's torque (the contact acts through wrenches, not hinge torques). */
static double control_torque(const capture_run *x, int iy) {
  const fmb_capture_scenario *sc = x->sc;
  const double *s = fmb_data_state_const(x->c.d);
  const fmb_model *m = x->c.m;
  double v = 0;
  for (int j = 0; j < sc->n_ctrl; j++)
    if (x->c.ctrl[j] == iy)
      v = -sc->kp * (s[m->qidx[iy]] - sc->ctrl_ref[j]) - sc->kd * s[m->nq + iy];
  return v;
}

static int capture_value(const fmbi_run *r, const fmbi_run_col *col, double *v, void *user) {
  (void)r;
  const capture_run *x = user;
  switch (col->kind) {
  case FMB_COL_TAU:
    return *v = control_torque(x, col->idx), 1;
  case C_TY:
    return *v = x->tq[col->idx], 1;
  case C_TYD:
    return *v = x->tqd[col->idx], 1;
  case C_TEUL:
    return *v = x->teul[col->idx], 1;
  case C_PHASE:
    return *v = x->phase, 1;
  case C_DEPTH:
    return *v = x->depth, 1;
  case C_FORCE:
    return *v = x->force, 1;
  case C_CLEAR:
    return *v = x->clear, 1;
  case C_LOSS:
    return *v = x->loss, 1;
  default:
    return 0;
  }
}

/* The VTK output: the scenario's shapes on the current model's bodies. */
static void capture_vtk_shapes(const fmbi_run *r, fmb_vtk_shapes *s, void *user) {
  (void)r;
  const capture_run *x = user;
  s->n = x->sc->n_shapes;
  s->shape = x->c.placed_def;
  s->body = x->c.shape_body;
}

/* A VTK frame's grasp (nozzle) frame, on the target body or after capture on the composite
 * through the weld (Rw, pw), and the contacts of the pairs with their forces (on b). */
static void capture_vtk_marks(const fmbi_run *r, fmb_vtk_marks *mk, void *user) {
  (void)r;
  const capture_run *x = user;
  const fmb_capture_scenario *sc = x->sc;
  double p[3], A[9], Rt[9], pt[3];
  fmb_data_body_pose(x->c.d, x->c.post ? x->comp : x->tb, p, A);
  if (x->c.post) { /* target frame: A Rw, at p + A pw */
    m3_mul(Rt, A, x->Rw);
    m3_mulv(pt, A, x->pw);
    v3_add(pt, pt, p);
  } else {
    memcpy(Rt, A, sizeof Rt);
    v3_copy(pt, p);
  }
  mk->has_grasp = 1;
  m3_mul(mk->grasp_R, Rt, sc->grasp_R);
  m3_mulv(mk->grasp_pos, Rt, sc->grasp_pos);
  v3_add(mk->grasp_pos, mk->grasp_pos, pt);
  mk->n_contacts = 0;
  for (int k = 0; k < sc->n_pairs && !x->c.post && mk->n_contacts < FMB_VTK_MAX_CONTACTS; k++) {
    fmb_contact_result cr;
    fmb_error e2;
    if (fmb_contact_pair_eval(x->c.m, x->c.d, &x->c.pairs[k], &sc->ccd, NULL, &cr, &e2) == FMB_OK &&
        cr.prox.intersecting) {
      v3_copy(mk->contact_pos[mk->n_contacts], cr.prox.point);
      v3_copy(mk->contact_force[mk->n_contacts++], cr.force_b);
    }
  }
}

static void capture_summary(const fmbi_run *r, FILE *fp, void *user) {
  (void)r;
  const capture_run *x = user;
  const fmb_capture_run_report *rep = x->rep;
  double peak[CAP_MAX_TIPS];
  for (int i = 0; i < x->n_tips; i++) /* fmax ignores the NaN residual of no capture */
    peak[i] = fmax(x->tip_max[i], x->tip_residual[i]);
  fmbi_json_bool(fp, "contact", rep->contact);
  fmbi_json_num(fp, "t_contact_s", rep->contact ? rep->t_contact : NAN);
  fmbi_json_num(fp, "max_contact_depth_m", rep->max_depth);
  fmbi_json_num(fp, "max_contact_force_N", rep->max_force);
  fmbi_json_num(fp, "contact_impulse_Ns", rep->contact_impulse);
  fmbi_json_bool(fp, "captured", rep->captured);
  fmbi_json_num(fp, "t_capture_s", rep->captured ? rep->t_capture : NAN);
  fmbi_json_vec(fp, "capture_offset_m", rep->capture_offset, 3);
  fmbi_json_num(fp, "capture_angle_rad", rep->capture_angle);
  fmbi_json_num(fp, "capture_energy_lost_J", rep->capture.energy_lost);
  fmbi_json_num(fp, "capture_momentum_error", rep->capture.momentum_error);
  fmbi_json_num(fp, "capture_angular_momentum_error", rep->capture.angmom_error);
  fmbi_json_num(fp, "clearance_min_m", rep->clearance_min);
  fmbi_json_num(fp, "t_clearance_min_s", rep->t_clearance_min);
  fmbi_json_str(fp, "clearance_min_pair", rep->clearance_pair);
  fmbi_json_int(fp, "clearance_warnings", rep->clearance_warnings);
  fmbi_json_named(fp, "max_tip_deflection_m", x->n_tips, x->tip_column, x->tip_max);
  fmbi_json_named(fp, "residual_tip_deflection_m", x->n_tips, x->tip_column, x->tip_residual);
  fmbi_json_named(fp, "peak_tip_deflection_m", x->n_tips, x->tip_column, peak);
}

fmb_status fmb_capture_run(const fmb_capture_scenario *sc, const fmb_run_options *ro,
                           const char *csv_path, fmb_capture_run_report *rep, fmb_error *err) {
  static const char *const extra[] = {"phase", "contact_depth", "contact_force", "clearance_min",
                                      "energy_capture_loss"};
  fmb_capture_run_report local_rep;
  if (!rep)
    rep = &local_rep;
  memset(rep, 0, sizeof *rep);
  capture_run *x = calloc(1, sizeof *x); /* large (the phase's shape tables): off the stack */
  if (!x)
    return fmb_errorf(err, FMB_ERR_NOMEM, sc->file, 0, NULL, "out of memory for the capture run");
  x->sc = sc, x->rep = rep;
  x->tb = fmb_model_find_body(sc->model, sc->target_body);
  x->gb = fmb_model_find_body(sc->model, sc->gripper_body);
  static const fmbi_run_hooks hooks = {.what = "capture",
                                       .fixed_step_only = 1,
                                       .outputs_every_sample = 1,
                                       .setup = capture_setup,
                                       .advance = capture_advance,
                                       .after_sample = capture_after,
                                       .event = capture_event,
                                       .column = capture_column,
                                       .value = capture_value,
                                       .summary = capture_summary,
                                       .vtk_shapes = capture_vtk_shapes,
                                       .vtk_marks = capture_vtk_marks,
                                       .extra_columns = extra,
                                       .n_extra = 5};
  fmb_file_list inputs = {0}; /* what the scenario read: its model's URDFs and modal files */
  if (fmb_spec_inputs(sc->spec, &inputs) != 0) {
    free(inputs.e);
    free(x);
    return fmb_errorf(err, FMB_ERR_NOMEM, sc->file, 0, NULL, "out of memory");
  }
  fmbi_run_base base = {.file = sc->file,
                        .model_file = sc->model_file,
                        .inputs = &inputs,
                        .model = sc->model,
                        .t_final = sc->t_final,
                        .dt = sc->dt,
                        .output_every = sc->output_every,
                        .method = sc->method,
                        .options = sc->options,
                        .state0 = sc->state0,
                        .momentum_conserved = 1, /* contact forces are internal */
                        .overrides = sc->load.overrides};
  fmb_status st = fmbi_run_execute(&base, ro, &hooks, x, csv_path, &rep->run, err);
  free(inputs.e);
  fmb_data_free(x->dpost);
  fmb_model_free(x->post);
  fmb_model_spec_free(x->pspec);
  free(x);
  return st;
}
