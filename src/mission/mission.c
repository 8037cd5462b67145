/* The closed loop of the missions (paper §5.2, Fig. 19-20: "the Planning and Controller",
 * "the Multibody Dynamic" and their connection in Simulink) and the run of a mission
 * scenario (paper §6).
 *
 * fmb_loop is the Simulink loop as a C object: the plant (fmb_data) integrated with a fixed
 * step, a controller callback at every control instant (zero-order hold between instants),
 * prescribed coordinates driven by a trajectory callback (their accelerations imposed by the
 * core's reduced solve, their positions and rates overwritten after each step so that
 * integration error never accumulates in them), and joint locks. All memory is allocated by
 * fmb_loop_create; fmb_loop_step allocates nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/number_format.h"
#include "flexmb/mission.h"
#include "util/clock.h"
#include "io/csv.h"
#include "run/columns.h"
#include "run/run_options.h"

struct fmb_loop {
  const fmb_model *m;
  fmb_data *d;
  fmb_stepper *stp;
  int ny, nstate, base_body;
  double dt;
  long control_every, k, ctrl_done; /* ctrl_done: step index of the last controller call */
  fmb_controller_fn ctrl;
  void *ctrl_user;
  fmb_trajectory_fn traj;
  void *traj_user;
  char *presc, *locked;
  double *hold;           /* [ny] value of held / locked coordinates */
  double *tau, wrench[6]; /* controller output in force */
  double *ty, *tyd, *tydd;
  double *ds;
  /* impulsive lock */
  double *Zr, *zr, *xr, *work;
  int *iwork, *ridx;
  int traj_failed;
};

static fmb_status loop_fail(fmb_error *err, fmb_status st, double t, const char *where,
                            const char *msg) {
  if (err) {
    fmb_error_clear(err);
    err->status = st;
    err->time = t;
    snprintf(err->where, sizeof err->where, "%s", where);
    snprintf(err->msg, sizeof err->msg, "%s", msg);
  }
  return st;
}

void fmb_loop_options_default(fmb_loop_options *o) {
  memset(o, 0, sizeof *o);
  o->dt = 0.01;
  o->control_dt = 0.01;
  o->method = FMB_METHOD_GILL;
  fmb_options_default(&o->options);
  o->base_body = 0;
}

/* Trajectory values at t: held coordinates at their value, then the callback's. */
static int fill_traj(fmb_loop *L, double t) {
  for (int i = 0; i < L->ny; i++) {
    L->ty[i] = L->hold[i];
    L->tyd[i] = 0;
    L->tydd[i] = 0;
  }
  if (L->traj && L->traj(t, L->ty, L->tyd, L->tydd, L->traj_user) != 0) {
    L->traj_failed = 1;
    return -1;
  }
  return 0;
}

static int loop_prescribe_cb(double t, const double *state, double *ydd, void *user) {
  (void)state;
  fmb_loop *L = user;
  if (fill_traj(L, t) != 0)
    return -1;
  for (int i = 0; i < L->ny; i++)
    if (L->locked[i])
      ydd[i] = 0.0;
    else if (L->presc[i])
      ydd[i] = L->tydd[i];
  return 0;
}

static int loop_input_cb(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)state;
  fmb_loop *L = user;
  for (int i = 0; i < L->ny; i++)
    tau[i] += L->tau[i];
  for (int k = 0; k < 6; k++)
    wrench[6 * L->base_body + k] += L->wrench[k];
  return 0;
}

fmb_loop *fmb_loop_create(const fmb_model *m, const fmb_loop_options *o, fmb_error *err) {
  fmb_loop_options def;
  if (!o) {
    fmb_loop_options_default(&def);
    o = &def;
  }
  if (!(o->dt > 0) || !isfinite(o->dt) || !(o->control_dt > 0) || !isfinite(o->control_dt) ||
      o->base_body < 0 || o->base_body >= fmb_model_nbody(m) ||
      (o->method != FMB_METHOD_GILL && o->method != FMB_METHOD_RK4)) {
    loop_fail(err, FMB_ERR_INPUT, NAN, "loop",
              "dt and control_dt must be > 0, base_body a body of the model, the method gill "
              "or rk4 (the loop steps with a fixed step)");
    return NULL;
  }
  fmb_loop *L = calloc(1, sizeof *L);
  if (!L) {
    loop_fail(err, FMB_ERR_NOMEM, NAN, "loop", "out of memory");
    return NULL;
  }
  int ny = fmb_model_ny(m), ns = fmb_model_nstate(m);
  L->m = m;
  L->ny = ny;
  L->nstate = ns;
  L->base_body = o->base_body;
  L->dt = o->dt;
  L->control_every = lround(o->control_dt / o->dt);
  if (L->control_every < 1)
    L->control_every = 1;
  L->d = fmb_data_create(m, &o->options, err);
  L->stp = fmb_stepper_create(o->method, ns);
  size_t sy = (size_t)(ny > 0 ? ny : 1);
  L->presc = calloc(sy, 1);
  L->locked = calloc(sy, 1);
  L->hold = calloc(sy, sizeof(double));
  L->tau = calloc(sy, sizeof(double));
  L->ty = calloc(sy, sizeof(double));
  L->tyd = calloc(sy, sizeof(double));
  L->tydd = calloc(sy, sizeof(double));
  L->ds = calloc((size_t)ns, sizeof(double));
  L->Zr = calloc(sy * sy, sizeof(double));
  L->zr = calloc(sy, sizeof(double));
  L->xr = calloc(sy, sizeof(double));
  L->work = calloc(sy * sy + 4 * sy, sizeof(double));
  L->iwork = calloc(2 * sy, sizeof(int));
  L->ridx = calloc(sy, sizeof(int));
  if (!L->d || !L->stp || !L->presc || !L->locked || !L->hold || !L->tau || !L->ty || !L->tyd ||
      !L->tydd || !L->ds || !L->Zr || !L->zr || !L->xr || !L->work || !L->iwork || !L->ridx) {
    if (L->d)
      loop_fail(err, FMB_ERR_NOMEM, NAN, "loop", "out of memory");
    fmb_loop_free(L);
    return NULL;
  }
  L->ctrl_done = -1;
  fmb_data_set_input(L->d, loop_input_cb, L);
  fmb_data_set_prescribe_fn(L->d, loop_prescribe_cb, L);
  return L;
}

void fmb_loop_free(fmb_loop *L) {
  if (!L)
    return;
  fmb_data_free(L->d);
  fmb_stepper_free(L->stp);
  free(L->presc), free(L->locked), free(L->hold), free(L->tau);
  free(L->ty), free(L->tyd), free(L->tydd), free(L->ds);
  free(L->Zr), free(L->zr), free(L->xr), free(L->work), free(L->iwork), free(L->ridx);
  free(L);
}

fmb_data *fmb_loop_data(fmb_loop *L) {
  return L->d;
}
void fmb_loop_set_controller(fmb_loop *L, fmb_controller_fn fn, void *user) {
  L->ctrl = fn;
  L->ctrl_user = user;
}
void fmb_loop_set_trajectory(fmb_loop *L, fmb_trajectory_fn fn, void *user) {
  L->traj = fn;
  L->traj_user = user;
}
double fmb_loop_time(const fmb_loop *L) {
  return fmb_data_time(L->d);
}
const double *fmb_loop_tau(const fmb_loop *L) {
  return L->tau;
}
const double *fmb_loop_base_wrench(const fmb_loop *L) {
  return L->wrench;
}
int fmb_loop_is_locked(const fmb_loop *L, int iy) {
  return iy >= 0 && iy < L->ny && L->locked[iy];
}

fmb_status fmb_loop_prescribe(fmb_loop *L, int iy, int on) {
  if (iy < 0 || iy >= L->ny)
    return FMB_ERR_INPUT;
  L->presc[iy] = (char)(on != 0);
  L->hold[iy] = fmb_data_state(L->d)[iy];
  return fmb_data_set_prescribed(L->d, iy, on || L->locked[iy]);
}

/* Impulsive lock: Delta ẏ_iy = -ẏ_iy, and for the free coordinates u
 *   Z_uu Delta ẏ_u = -Z_u,iy Delta ẏ_iy,
 * so that (Z ẏ)_u, the generalized momentum of every free coordinate (the base's included),
 * is unchanged. Coordinates already prescribed keep their rates. */
fmb_status fmb_loop_lock(fmb_loop *L, int iy, fmb_error *err) {
  if (iy < 0 || iy >= L->ny)
    return loop_fail(err, FMB_ERR_INPUT, NAN, "lock", "coordinate index out of range");
  if (L->locked[iy])
    return FMB_OK;
  double *s = fmb_data_state(L->d);
  int ny = L->ny;
  double v = s[ny + iy];
  if (v != 0.0) {
    fmb_status st = fmb_mass_matrix_eval(L->m, L->d, fmb_data_time(L->d), s, err);
    if (st != FMB_OK)
      return st;
    const double *Z = fmb_data_Z(L->d);
    int nu = 0;
    for (int i = 0; i < ny; i++)
      if (i != iy && !fmb_data_is_prescribed(L->d, i))
        L->ridx[nu++] = i;
    for (int a = 0; a < nu; a++) {
      L->zr[a] = Z[L->ridx[a] * ny + iy] * v;
      for (int b = 0; b < nu; b++)
        L->Zr[a * nu + b] = Z[L->ridx[a] * ny + L->ridx[b]];
    }
    int iters;
    if (nu > 0 &&
        fmb_solve_gauss(nu, L->Zr, L->zr, L->xr, 1e-13, 20, L->work, L->iwork, &iters) != FMB_OK)
      return loop_fail(err, FMB_ERR_NUMERIC, fmb_data_time(L->d), "lock",
                       "singular Z_uu in the locking impulse");
    for (int a = 0; a < nu; a++)
      s[ny + L->ridx[a]] += L->xr[a];
    s[ny + iy] = 0.0;
  }
  L->locked[iy] = 1;
  L->hold[iy] = s[iy];
  return fmb_data_set_prescribed(L->d, iy, 1);
}

fmb_status fmb_loop_control(fmb_loop *L, fmb_error *err) {
  double t = fmb_data_time(L->d);
  if (!L->ctrl || L->k % L->control_every != 0 || L->ctrl_done == L->k)
    return FMB_OK;
  L->ctrl_done = L->k;
  if (err)
    fmb_error_clear(err);
  if (L->ctrl(t, fmb_data_state(L->d), L->tau, L->wrench, L->ctrl_user) != 0) {
    if (err && err->status != FMB_OK)
      return err->status;
    return loop_fail(err, FMB_ERR_INPUT, t, "controller", "the controller reported a failure");
  }
  return FMB_OK;
}

fmb_status fmb_loop_step(fmb_loop *L, fmb_error *err) {
  double *s = fmb_data_state(L->d);
  double t = fmb_data_time(L->d);
  fmb_status cst = fmb_loop_control(L, err);
  if (cst != FMB_OK)
    return cst;
  L->traj_failed = 0;
  fmb_status st = fmb_step(L->m, L->d, L->stp, L->dt, err);
  if (st != FMB_OK)
    return L->traj_failed ? loop_fail(err, FMB_ERR_INPUT, t, "trajectory",
                                      "the trajectory callback reported a failure")
                          : st;
  L->k++;
  double tn = (double)L->k * L->dt;
  fmb_data_set_time(L->d, tn);
  /* impose the plan exactly: overwrite prescribed positions and rates */
  int any = 0;
  for (int i = 0; i < L->ny; i++)
    any |= L->presc[i] | L->locked[i];
  if (any) {
    if (fill_traj(L, tn) != 0)
      return loop_fail(err, FMB_ERR_INPUT, tn, "trajectory",
                       "the trajectory callback reported a failure");
    for (int i = 0; i < L->ny; i++) {
      if (L->locked[i]) {
        s[i] = L->hold[i];
        s[L->ny + i] = 0.0;
      } else if (L->presc[i]) {
        s[i] = L->ty[i];
        s[L->ny + i] = L->tyd[i];
      }
    }
  }
  return FMB_OK;
}

fmb_status fmb_loop_hinge_torques(fmb_loop *L, double *total, double *applied, double *constraint,
                                  fmb_error *err) {
  fmb_status st = fmb_forward(L->m, L->d, fmb_data_time(L->d), fmb_data_state(L->d), L->ds, err);
  if (st != FMB_OK)
    return st;
  const double *ap = fmb_data_applied_forces(L->d), *lam = fmb_data_constraint_forces(L->d);
  for (int i = 0; i < L->ny; i++) {
    if (total)
      total[i] = ap[i] + lam[i];
    if (applied)
      applied[i] = ap[i];
    if (constraint)
      constraint[i] = lam[i];
  }
  return FMB_OK;
}

/* ---------------------------------------------------------------------------------------
 * Mission runs (paper §6)
 * ------------------------------------------------------------------------------------- */

typedef struct mission_ctx {
  const fmb_model *m;
  const fmb_mission *ms;
  int ny, base_yoff, nj;
  fmb_poly poly[FMB_MISSION_MAX_JOINTS];
  fmb_spline *spline; /* circle: the IK solution along the path */
  fmb_joint_ctrl *jc;
  int joints_locked;
  double q[FMB_MISSION_MAX_JOINTS], qd[FMB_MISSION_MAX_JOINTS], qdd[FMB_MISSION_MAX_JOINTS];
  double tj[FMB_MISSION_MAX_JOINTS];
  fmb_error *err;
} mission_ctx;

static void plan_eval(mission_ctx *c, double t) {
  if (c->spline) {
    fmb_spline_eval(c->spline, t, c->q, c->qd, c->qdd);
    return;
  }
  for (int k = 0; k < c->nj; k++)
    fmb_poly_eval(&c->poly[k], t, &c->q[k], &c->qd[k], &c->qdd[k]);
}

static int mission_traj(double t, double *y, double *yd, double *ydd, void *user) {
  mission_ctx *c = user;
  plan_eval(c, t);
  for (int k = 0; k < c->nj; k++) {
    int i = c->ms->joint_iy[k];
    y[i] = c->q[k];
    yd[i] = c->qd[k];
    ydd[i] = c->qdd[k];
  }
  return 0;
}

/* The mission's controller: base attitude hold (GNC of the base) and, in computed-torque
 * mode, the joint controller. */
static int mission_controller(double t, const double *state, double *tau, double wrench[6],
                              void *user) {
  mission_ctx *c = user;
  const fmb_mission *ms = c->ms;
  for (int k = 0; k < 6; k++)
    wrench[k] = 0.0;
  if (ms->base == FMB_BASE_ATTITUDE_HOLD && c->base_yoff >= 0)
    fmb_attitude_hold_torque(&ms->base_gains, state, c->ny, c->base_yoff, wrench + 3);
  if (ms->control != FMB_CONTROL_COMPUTED_TORQUE)
    return 0;
  for (int k = 0; k < c->nj; k++)
    tau[ms->joint_iy[k]] = 0.0;
  if (c->joints_locked)
    return 0;
  plan_eval(c, t);
  if (fmb_joint_ctrl_torque(c->jc, t, state, c->q, c->qd, c->qdd, ms->kp, ms->kd, ms->tau_max,
                            wrench, c->tj, c->err) != FMB_OK)
    return -1;
  for (int k = 0; k < c->nj; k++)
    tau[ms->joint_iy[k]] = c->tj[k];
  return 0;
}

/* CSV columns of a mission: those of fmb_csv_columns plus target pose and phi. */
enum {
  MC_TGT = FMB_COL_STANDARD_END, /* target_x/y/z/alpha/beta/gamma (idx 0-5) */
  MC_PHI
};
typedef struct {
  int kind, idx;
} mcol;

static int map_column(const fmb_model *m, const char *name, mcol *c) {
  static const char *const pose[6] = {"x", "y", "z", "alpha", "beta", "gamma"};
  static const struct {
    const char *name;
    int kind;
  } fixed[] = {{"t", FMB_COL_T},
               {"energy_kinetic", FMB_COL_EK},
               {"energy_elastic", FMB_COL_EE},
               {"energy_total", FMB_COL_ET},
               {"work_input", FMB_COL_WI},
               {"work_damping", FMB_COL_WD},
               {"phi", MC_PHI}};
  char buf[FMB_NAME_MAX + 16];
  c->idx = 0;
  for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
    if (!strcmp(name, fixed[k].name))
      return c->kind = fixed[k].kind, 1;
  int iy = fmb_model_find_coord(m, name);
  if (iy >= 0)
    return c->kind = FMB_COL_Y, c->idx = iy, 1;
  if (name[0] == 'd' && (iy = fmb_model_find_coord(m, name + 1)) >= 0)
    return c->kind = FMB_COL_YD, c->idx = iy, 1;
  if (!strncmp(name, "tau_", 4) && (iy = fmb_model_find_coord(m, name + 4)) >= 0)
    return c->kind = FMB_COL_TAU, c->idx = iy, 1;
  if (fmb_column_parse_vector(name, &c->kind, &c->idx))
    return 1;
  for (int k = 0; k < 6; k++) {
    snprintf(buf, sizeof buf, "target_%s", pose[k]);
    if (!strcmp(name, buf))
      return c->kind = MC_TGT, c->idx = k, 1;
  }
  for (int b = 0; b < fmb_model_nbody(m); b++)
    if (fmb_model_body_has_tip(m, b)) {
      fmb_tip_column_name(m, b, buf, sizeof buf);
      if (!strcmp(name, buf))
        return c->kind = FMB_COL_TIP, c->idx = b, 1;
    }
  return 0;
}

static fmb_status run_fail(fmb_error *err, fmb_status st, const char *file, const char *where,
                           const char *fmt, double v) {
  fmb_error_clear(err);
  err->status = st;
  snprintf(err->file, sizeof err->file, "%s", file);
  snprintf(err->where, sizeof err->where, "%s", where);
  snprintf(err->msg, sizeof err->msg, fmt, v);
  return st;
}

/* Task frame (position, rotation) of the mission in the inertial frame, at the state in d
 * (after fmb_outputs_eval). */
static void task_frame(const fmb_mission *ms, const fmb_data *d, double p[3], double R[9]) {
  double r[3], A[9];
  fmb_data_body_pose(d, ms->task_body, r, A);
  for (int i = 0; i < 3; i++) {
    p[i] = r[i];
    for (int k = 0; k < 3; k++)
      p[i] += A[3 * i + k] * ms->task_offset[k];
    for (int j = 0; j < 3; j++) {
      double v = 0;
      for (int k = 0; k < 3; k++)
        v += A[3 * i + k] * ms->task_rot[3 * k + j];
      R[3 * i + j] = v;
    }
  }
}

/* angle of the rotation Ra Rb^T */
static double rot_angle(const double Ra[9], const double Rb[9]) {
  double tr = 0;
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      tr += Ra[3 * i + k] * Rb[3 * i + k];
  double c = 0.5 * (tr - 1.0);
  double w[3], E[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double v = 0;
      for (int k = 0; k < 3; k++)
        v += Ra[3 * i + k] * Rb[3 * j + k];
      E[3 * i + j] = v;
    }
  w[0] = 0.5 * (E[7] - E[5]), w[1] = 0.5 * (E[2] - E[6]), w[2] = 0.5 * (E[3] - E[1]);
  return atan2(sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), c);
}

/* Express an inertial pose in the base frame O1: p_rel = A01^T (p - r1), R_rel = A01^T R. */
static void to_base_frame(const fmb_data *d, int base, const double p[3], const double R[9],
                          double pr[3], double Rr[9]) {
  double r1[3], A1[9];
  fmb_data_body_pose(d, base, r1, A1);
  for (int i = 0; i < 3; i++) {
    pr[i] = 0;
    for (int k = 0; k < 3; k++)
      pr[i] += A1[3 * k + i] * (p[k] - r1[k]);
    for (int j = 0; j < 3; j++) {
      double v = 0;
      for (int k = 0; k < 3; k++)
        v += A1[3 * k + i] * R[3 * k + j];
      Rr[3 * i + j] = v;
    }
  }
}

#define MC_MAX 1024

typedef struct run_bufs {
  mcol cols[MC_MAX];
  char names[MC_MAX][FMB_NAME_MAX];
} run_bufs;

fmb_status fmb_mission_run(const fmb_scenario *sc, const fmb_mission *ms, const fmb_run_options *ro,
                           const char *csv_path, fmb_mission_summary *sum, fmb_error *err) {
  const fmb_model *m = sc->model;
  fmb_mission_summary dummy;
  if (!sum)
    sum = &dummy;
  memset(sum, 0, sizeof *sum);
  fmb_error_clear(err);
  int ny = fmb_model_ny(m), nj = ms->n_joints, nb = fmb_model_nbody(m);
  double dt = ro && ro->dt_set ? ro->dt : sc->dt;
  double tf = ro && ro->t_final_set ? ro->t_final : sc->t_final;
  int every = ro && ro->output_every_set ? ro->output_every : sc->output_every;
  fmb_loop_options lo;
  fmb_loop_options_default(&lo);
  lo.dt = dt;
  lo.control_dt = ms->control_dt > 0 ? ms->control_dt : dt;
  lo.method = ro && ro->method_set ? ro->method : sc->method;
  lo.options = fmb_run_path(&sc->options, ro);
  if (!(dt > 0) || !(tf > 0) || every < 1)
    return run_fail(err, FMB_ERR_INPUT, sc->file, "dt", "dt and t_final must be > 0%.0s", 0);
  if (lo.method != FMB_METHOD_GILL && lo.method != FMB_METHOD_RK4)
    return run_fail(err, FMB_ERR_INPUT, sc->file, "integrator",
                    "missions step with a fixed step and a fixed control rate: use gill or rk4%.0s",
                    0);
  for (int b = 0; b < nb; b++)
    for (int k = 0; k < fmb_model_body_nmodes(m, b); k++)
      if (fmb_model_mode_omega(m, b, k) * dt > lo.options.max_omega_dt)
        return run_fail(err, FMB_ERR_INPUT, sc->file, fmb_model_body_name(m, b),
                        "dt too large for the body's modes (explicit integrator unstable): use "
                        "dt <= %.3g s",
                        lo.options.max_omega_dt / fmb_model_mode_omega(m, b, k));
  if (nj < 1 || nj > FMB_MISSION_MAX_JOINTS || ms->task_body < 0 || ms->task_body >= nb)
    return run_fail(err, FMB_ERR_INPUT, ms->file, "mission", "bad mission (joints, task body)%.0s",
                    0);
  long nsteps = lround(tf / dt);
  if (nsteps < 1)
    nsteps = 1;
  double t_lock = ms->t_move;
  sum->t_lock = t_lock;

  mission_ctx c;
  memset(&c, 0, sizeof c);
  c.m = m;
  c.ms = ms;
  c.ny = ny;
  c.nj = nj;
  c.err = err;
  c.base_yoff = -1;
  for (int j = 0; j < fmb_model_nhinge(m); j++)
    if (fmb_model_hinge_type(m, j) == FMB_HINGE_FREE && j == lo.base_body)
      c.base_yoff = fmb_model_hinge_yoff(m, j);

  fmb_status st = FMB_OK;
  fmb_loop *L = NULL;
  fmb_ik *ik = NULL;
  run_bufs *rb = NULL;
  FILE *fp = NULL;
  double *state0 = NULL, *tq = NULL, *lam = NULL, *samples = NULL;
  double pref = 0, lref = 0, ps = 0, ls = 0, dp = 0, dl = 0, t0w = fmb_now_s();
  ik = fmb_ik_create(m, nj, ms->joint_iy, ms->task_body, ms->task_offset, ms->task_rot, err);
  rb = malloc(sizeof *rb);
  state0 = malloc(sizeof(double) * (size_t)fmb_model_nstate(m));
  tq = calloc((size_t)ny, sizeof(double));
  lam = calloc((size_t)ny, sizeof(double));
  if (!ik || !rb || !state0 || !tq || !lam) {
    st = ik ? run_fail(err, FMB_ERR_NOMEM, "", "", "out of memory%.0s", 0) : err->status;
    goto done;
  }
  memcpy(state0, sc->state0, sizeof(double) * (size_t)fmb_model_nstate(m));
  double q0[FMB_MISSION_MAX_JOINTS], p0[3], R0[9];
  for (int k = 0; k < nj; k++)
    q0[k] = state0[ms->joint_iy[k]];
  if ((st = fmb_ik_forward(ik, q0, p0, R0, err)))
    goto done;

  /* --- the plan --- */
  if (ms->plan == FMB_PLAN_JOINT) {
    for (int k = 0; k < nj; k++)
      fmb_poly_init(&c.poly[k], ms->profile, q0[k], ms->q_final[k], ms->t_move);
  } else {
    /* eq. 129-138 in O1; the target's orientation stays the initial one (conventions §8). IK at
     * samples every ~ik_sample_dt, warm-started, the null-space term pulling toward the
     * configuration that puts the task frame on the circle's start. */
    long ns = lround(ms->t_move / ms->ik_sample_dt);
    if (ns < 2)
      ns = 2;
    /* samples on step boundaries: the spline's acceleration is linear inside every step,
     * which Gill/RK4 integrate exactly (a kink inside a step costs their order) */
    long nmove = lround(ms->t_move / dt);
    if (fabs((double)nmove * dt - ms->t_move) < 1e-9 * ms->t_move && nmove >= 2) {
      long k = ns < nmove ? ns : nmove;
      while (nmove % k != 0)
        k++;
      ns = k;
    }
    double h = ms->t_move / (double)ns;
    samples = malloc(sizeof(double) * (size_t)(nj * (ns + 1)));
    if (!samples) {
      st = run_fail(err, FMB_ERR_NOMEM, "", "", "out of memory%.0s", 0);
      goto done;
    }
    double q[FMB_MISSION_MAX_JOINTS], qref[FMB_MISSION_MAX_JOINTS], pd[3];
    fmb_ik_result res;
    memcpy(q, q0, sizeof(double) * (size_t)nj);
    for (long s = 0; s <= ns; s++) {
      fmb_circle_eval(&ms->circle, h * (double)s, pd, NULL, NULL);
      st = fmb_ik_solve(ik, pd, R0, s == 0 ? q0 : qref, q, &ms->ik, &res, err);
      if (st != FMB_OK) {
        size_t u = strlen(err->msg);
        double phi;
        fmb_poly_eval(&ms->circle.phi, h * (double)s, &phi, NULL, NULL);
        snprintf(err->msg + u, sizeof err->msg - u, " (circle at t = %.4g s, phi = %.4g deg)",
                 h * (double)s, phi * 180.0 / 3.14159265358979323846);
        snprintf(err->file, sizeof err->file, "%s", ms->file);
        err->line = ms->line;
        goto done;
      }
      if (s == 0)
        memcpy(qref, q, sizeof(double) * (size_t)nj);
      memcpy(samples + s * nj, q, sizeof(double) * (size_t)nj);
      sum->ik_max_pos_residual = fmax(sum->ik_max_pos_residual, res.pos_residual);
      sum->ik_max_rot_residual = fmax(sum->ik_max_rot_residual, res.rot_residual);
      sum->ik_samples++;
    }
    c.spline = fmb_spline_create((int)ns + 1, nj, h, samples, NULL, NULL);
    if (!c.spline) {
      st = run_fail(err, FMB_ERR_NOMEM, "", "", "out of memory%.0s", 0);
      goto done;
    }
    /* the run starts on the circle: the joints at the IK solution for t = 0 */
    for (int k = 0; k < nj; k++)
      state0[ms->joint_iy[k]] = samples[k];
  }

  /* --- the loop --- */
  if (!(L = fmb_loop_create(m, &lo, err))) {
    st = err->status;
    goto done;
  }
  fmb_data *d = fmb_loop_data(L);
  memcpy(fmb_data_state(d), state0, sizeof(double) * (size_t)fmb_model_nstate(m));
  fmb_data_set_time(d, 0.0);
  for (int k = 0; k < ms->n_hold; k++)
    if ((st = fmb_loop_prescribe(L, ms->hold_iy[k], 1)))
      goto done;
  fmb_loop_set_trajectory(L, mission_traj, &c);
  if (ms->control == FMB_CONTROL_PRESCRIBED) {
    for (int k = 0; k < nj; k++)
      if ((st = fmb_loop_prescribe(L, ms->joint_iy[k], 1)))
        goto done;
  } else {
    if (!(c.jc = fmb_joint_ctrl_create(m, &lo.options, nj, ms->joint_iy, err))) {
      st = err->status ? err->status : FMB_ERR_NOMEM;
      goto done;
    }
    for (int k = 0; k < ms->n_hold; k++)
      fmb_joint_ctrl_hold(c.jc, ms->hold_iy[k]);
  }
  if (ms->control == FMB_CONTROL_COMPUTED_TORQUE || ms->base == FMB_BASE_ATTITUDE_HOLD)
    fmb_loop_set_controller(L, mission_controller, &c);

  /* --- columns --- */
  int ncols = 0, nall = fmb_csv_columns(m, rb->names, MC_MAX - 8);
  if (nall > MC_MAX - 8) {
    st = run_fail(err, FMB_ERR_INPUT, sc->file, "columns", "too many columns%.0s", 0);
    goto done;
  }
  static const char *const extra[] = {"target_x",    "target_y",     "target_z", "target_alpha",
                                      "target_beta", "target_gamma", "phi"};
  int nextra = ms->plan == FMB_PLAN_CIRCLE ? 7 : 6;
  if (sc->n_columns > 0) {
    for (int k = 0; k < sc->n_columns && k < MC_MAX; k++)
      snprintf(rb->names[k], FMB_NAME_MAX, "%s", sc->columns[k]);
    nall = sc->n_columns < MC_MAX ? sc->n_columns : MC_MAX;
  } else {
    for (int k = 0; k < nextra; k++)
      snprintf(rb->names[nall++], FMB_NAME_MAX, "%s", extra[k]);
  }
  for (int k = 0; k < nall; k++) {
    if (!map_column(m, rb->names[k], &rb->cols[k])) {
      fmb_error_clear(err);
      err->status = st = FMB_ERR_INPUT;
      snprintf(err->file, sizeof err->file, "%s", sc->file);
      snprintf(err->where, sizeof err->where, "columns");
      snprintf(err->msg, sizeof err->msg, "unknown output column '%.60s' (see flexmb run --help)",
               rb->names[k]);
      goto done;
    }
    ncols++;
  }
  if (csv_path) {
    snprintf(sum->csv_path, sizeof sum->csv_path, "%s.partial", csv_path);
    if (!(fp = fopen(sum->csv_path, "w"))) {
      st = run_fail(err, FMB_ERR_IO, sum->csv_path, "", "cannot open the CSV for writing%.0s", 0);
      goto done;
    }
    fmb_csv_write_header(fp, rb->names, ncols);
  }

  /* --- summary bookkeeping --- */
  int tipb[FMB_MISSION_MAX_TIPS];
  for (int b = 0; b < nb && sum->n_tips < FMB_MISSION_MAX_TIPS; b++)
    if (fmb_model_body_has_tip(m, b)) {
      tipb[sum->n_tips] = b;
      fmb_tip_column_name(m, b, sum->tip_column[sum->n_tips], FMB_NAME_MAX);
      sum->n_tips++;
    }
  sum->n_joints = nj;
  for (int k = 0; k < nj; k++)
    snprintf(sum->joint_name[k], FMB_NAME_MAX, "%s", fmb_model_coord_name(m, ms->joint_iy[k]));
  fmb_outputs o = {0}, o0 = {0};
  double A10[9], pbase0[3];
  if ((st = fmb_outputs_eval(m, d, &o0, err)))
    goto done;
  fmb_data_body_pose(d, lo.base_body, pbase0, A10);
  memcpy(sum->base_pos0, o0.base_pos, sizeof sum->base_pos0);
  memcpy(sum->base_euler0, o0.base_euler, sizeof sum->base_euler0);
  pref = sqrt(o0.momentum[0] * o0.momentum[0] + o0.momentum[1] * o0.momentum[1] +
              o0.momentum[2] * o0.momentum[2]);
  lref =
      sqrt(o0.angmom[0] * o0.angmom[0] + o0.angmom[1] * o0.angmom[1] + o0.angmom[2] * o0.angmom[2]);
  double R0rel[9];
  {
    double pt[3], Rt[9], prl[3];
    task_frame(ms, d, pt, Rt);
    to_base_frame(d, lo.base_body, pt, Rt, prl, R0rel);
  }
  for (long k = 0; k <= nsteps; k++) {
    double t = fmb_loop_time(L);
    /* lock at the end of the motion */
    if (ms->lock_after_motion && !c.joints_locked && t >= t_lock - 1e-9 * dt) {
      for (int j = 0; j < nj; j++)
        if ((st = fmb_loop_lock(L, ms->joint_iy[j], err)))
          goto done;
      c.joints_locked = 1;
      if (ms->control == FMB_CONTROL_COMPUTED_TORQUE) {
        /* the controller's joint torques stop at the lock */
        double *tau = (double *)fmb_loop_tau(L);
        for (int j = 0; j < nj; j++)
          tau[ms->joint_iy[j]] = 0.0;
      }
    }
    /* outputs at t (the torque row: what acts from t on; the controller runs first) */
    if ((st = fmb_loop_control(L, err)))
      goto done;
    if ((st = fmb_loop_hinge_torques(L, tq, NULL, lam, err)))
      goto done;
    if ((st = fmb_outputs_eval(m, d, &o, err)))
      goto done;
    int moving = t < t_lock - 1e-9 * dt;
    for (int i = 0; i < sum->n_tips; i++) {
      double v = fabs(fmb_data_tip_deflection(m, d, tipb[i]));
      if (t <= t_lock + 1e-9 * dt)
        sum->tip_max_motion[i] = fmax(sum->tip_max_motion[i], v);
      else
        sum->tip_max_residual[i] = fmax(sum->tip_max_residual[i], v);
    }
    for (int j = 0; j < nj; j++) {
      int i = ms->joint_iy[j];
      if (moving || !c.joints_locked)
        sum->peak_torque_motion[j] = fmax(sum->peak_torque_motion[j], fabs(tq[i]));
      else
        sum->peak_torque_locked[j] = fmax(sum->peak_torque_locked[j], fabs(lam[i]));
    }
    double rb1[3], A1[9];
    fmb_data_body_pose(d, lo.base_body, rb1, A1);
    double dr[3] = {rb1[0] - pbase0[0], rb1[1] - pbase0[1], rb1[2] - pbase0[2]};
    sum->base_pos_excursion =
        fmax(sum->base_pos_excursion, sqrt(dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2]));
    sum->base_rot_excursion = fmax(sum->base_rot_excursion, rot_angle(A1, A10));
    for (int r = 0; r < 3; r++) {
      dp = fmax(dp, fabs(o.momentum[r] - o0.momentum[r]));
      dl = fmax(dl, fabs(o.angmom[r] - o0.angmom[r]));
    }
    ps = fmax(ps, o.momentum_scale);
    ls = fmax(ls, o.angmom_scale);
    /* task frame relative to O1 against the plan */
    double pt[3], Rt[9], prl[3], Rrl[9], pplan[3], phi = 0;
    task_frame(ms, d, pt, Rt);
    to_base_frame(d, lo.base_body, pt, Rt, prl, Rrl);
    if (ms->plan == FMB_PLAN_CIRCLE) {
      fmb_circle_eval(&ms->circle, t, pplan, NULL, NULL);
      fmb_poly_eval(&ms->circle.phi, t, &phi, NULL, NULL);
      double e[3] = {prl[0] - pplan[0], prl[1] - pplan[1], prl[2] - pplan[2]};
      sum->track_max_pos_error =
          fmax(sum->track_max_pos_error, sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
      sum->track_max_rot_error = fmax(sum->track_max_rot_error, rot_angle(Rrl, R0rel));
    } else {
      double Rp[9];
      plan_eval(&c, t);
      if ((st = fmb_ik_forward(ik, c.q, pplan, Rp, err)))
        goto done;
      double e[3] = {prl[0] - pplan[0], prl[1] - pplan[1], prl[2] - pplan[2]};
      sum->track_max_pos_error =
          fmax(sum->track_max_pos_error, sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
      sum->track_max_rot_error = fmax(sum->track_max_rot_error, rot_angle(Rrl, Rp));
    }
    if (fp && (k % every == 0 || k == nsteps)) {
      double eul[3];
      fmb_matrix_to_euler_xyz(Rt, eul);
      fmb_csv_row row;
      fmb_csv_row_begin(&row, fp);
      for (int cc = 0; cc < ncols; cc++) {
        int i = rb->cols[cc].idx;
        double v = 0;
        switch (rb->cols[cc].kind) {
        case FMB_COL_TAU:
          v = tq[i];
          break;
        case MC_TGT:
          v = i < 3 ? pt[i] : eul[i - 3];
          break;
        case MC_PHI:
          v = phi;
          break;
        default:
          v = fmb_column_value(m, d, &o, rb->cols[cc].kind, i);
          break;
        }
        fmb_csv_row_put(&row, v);
      }
      fmb_csv_row_end(&row);
      if (ferror(fp)) {
        st = run_fail(err, FMB_ERR_IO, sum->csv_path, "", "error writing the CSV%.0s", 0);
        goto done;
      }
      sum->rows++;
    }
    if (k == nsteps)
      break;
    if ((st = fmb_loop_step(L, err)))
      goto done;
    sum->steps++;
  }
  memcpy(sum->base_pos1, o.base_pos, sizeof sum->base_pos1);
  memcpy(sum->base_euler1, o.base_euler, sizeof sum->base_euler1);
  sum->completed = 1;
done:
  if (L) {
    sum->t_end = fmb_loop_time(L);
    sum->momentum_drift = dp / fmax(fmax(pref, ps), 1e-300);
    sum->angmom_drift = dl / fmax(fmax(lref, ls), 1e-300);
  }
  sum->wall_s = fmb_now_s() - t0w;
  if (fp && fclose(fp) != 0 && st == FMB_OK)
    st = run_fail(err, FMB_ERR_IO, sum->csv_path, "", "error writing the CSV%.0s", 0);
  if (csv_path && fp) {
    if (st == FMB_OK) {
      if (rename(sum->csv_path, csv_path) != 0)
        st = run_fail(err, FMB_ERR_IO, csv_path, "", "cannot rename the CSV into place%.0s", 0);
      else
        snprintf(sum->csv_path, sizeof sum->csv_path, "%s", csv_path);
    } else {
      size_t u = strlen(err->msg);
      snprintf(err->msg + u, sizeof err->msg - u,
               "; mission stopped at t = %.6g s of %g s, the %ld rows computed are kept in '%s'",
               sum->t_end, tf, sum->rows, sum->csv_path);
    }
  }
  if (st != FMB_OK)
    sum->completed = 0;
  fmb_loop_free(L);
  fmb_ik_free(ik);
  fmb_joint_ctrl_free(c.jc);
  fmb_spline_free(c.spline);
  free(rb), free(state0), free(tq), free(lam), free(samples);
  return st;
}

/* ---------------------------------------------------------------------------------------
 * Summary
 * ------------------------------------------------------------------------------------- */

static void json_num(FILE *fp, double v) {
  if (isfinite(v))
    fprintf(fp, "%.10g", v);
  else
    fprintf(fp, "null");
}

static void json_obj(FILE *fp, const char *key, int n, const char (*names)[FMB_NAME_MAX],
                     const double *v, int last) {
  fprintf(fp, "  \"%s\": {", key);
  for (int i = 0; i < n; i++) {
    fprintf(fp, "%s\"%s\": ", i ? ", " : "", names[i]);
    json_num(fp, v[i]);
  }
  fprintf(fp, "}%s\n", last ? "" : ",");
}

static void json_vec(FILE *fp, const char *key, const double *v, int n) {
  fprintf(fp, "  \"%s\": [", key);
  for (int i = 0; i < n; i++) {
    if (i)
      fprintf(fp, ", ");
    json_num(fp, v[i]);
  }
  fprintf(fp, "],\n");
}

static const char *plan_name(const fmb_mission *ms) {
  return ms->plan == FMB_PLAN_CIRCLE ? "circle" : "joint";
}
static const char *profile_name(const fmb_mission *ms) {
  return ms->profile == FMB_PROFILE_QUINTIC ? "quintic" : "cubic";
}

fmb_status fmb_mission_write_summary(const char *path, const fmb_scenario *sc,
                                     const fmb_mission *ms, const fmb_mission_summary *s,
                                     fmb_error *err) {
  FILE *fp = fopen(path, "w");
  if (!fp)
    return run_fail(err, FMB_ERR_IO, path, "", "cannot open the summary for writing%.0s", 0);
  double dpos[3], deul[3];
  for (int i = 0; i < 3; i++) {
    dpos[i] = s->base_pos1[i] - s->base_pos0[i];
    deul[i] = s->base_euler1[i] - s->base_euler0[i];
  }
  fprintf(fp, "{\n  \"scenario\": \"%s\",\n  \"model\": \"%s\",\n", sc->file, sc->model_file);
  fprintf(fp, "  \"plan\": \"%s\",\n  \"profile\": \"%s\",\n  \"control\": \"%s\",\n",
          plan_name(ms), profile_name(ms),
          ms->control == FMB_CONTROL_PRESCRIBED ? "prescribed" : "computed_torque");
  fprintf(fp, "  \"base_mode\": \"%s\",\n", ms->base == FMB_BASE_FREE ? "free" : "attitude_hold");
  fprintf(fp, "  \"t_move_s\": ");
  json_num(fp, s->t_lock);
  fprintf(fp, ",\n  \"t_end_s\": ");
  json_num(fp, s->t_end);
  fprintf(fp, ",\n  \"completed\": %s,\n", s->completed ? "true" : "false");
  json_obj(fp, "max_tip_deflection_m", s->n_tips, s->tip_column, s->tip_max_motion, 0);
  json_obj(fp, "residual_tip_deflection_m", s->n_tips, s->tip_column, s->tip_max_residual, 0);
  double peak[FMB_MISSION_MAX_TIPS];
  for (int i = 0; i < s->n_tips; i++)
    peak[i] = fmax(s->tip_max_motion[i], s->tip_max_residual[i]);
  json_obj(fp, "peak_tip_deflection_m", s->n_tips, s->tip_column, peak, 0);
  json_vec(fp, "base_position_start_m", s->base_pos0, 3);
  json_vec(fp, "base_position_end_m", s->base_pos1, 3);
  json_vec(fp, "base_position_change_m", dpos, 3);
  json_vec(fp, "base_euler_start_rad", s->base_euler0, 3);
  json_vec(fp, "base_euler_end_rad", s->base_euler1, 3);
  json_vec(fp, "base_euler_change_rad", deul, 3);
  fprintf(fp, "  \"base_max_position_excursion_m\": ");
  json_num(fp, s->base_pos_excursion);
  fprintf(fp, ",\n  \"base_max_rotation_excursion_rad\": ");
  json_num(fp, s->base_rot_excursion);
  fprintf(fp, ",\n");
  json_obj(fp, "peak_joint_torque_Nm", s->n_joints, s->joint_name, s->peak_torque_motion, 0);
  json_obj(fp, "peak_lock_torque_Nm", s->n_joints, s->joint_name, s->peak_torque_locked, 0);
  fprintf(fp, "  \"ik_samples\": %d,\n  \"ik_max_position_residual_m\": ", s->ik_samples);
  json_num(fp, s->ik_max_pos_residual);
  fprintf(fp, ",\n  \"ik_max_orientation_residual_rad\": ");
  json_num(fp, s->ik_max_rot_residual);
  fprintf(fp, ",\n  \"tracking_max_position_error_m\": ");
  json_num(fp, s->track_max_pos_error);
  fprintf(fp, ",\n  \"tracking_max_orientation_error_rad\": ");
  json_num(fp, s->track_max_rot_error);
  fprintf(fp, ",\n  \"momentum_drift\": ");
  json_num(fp, s->momentum_drift);
  fprintf(fp, ",\n  \"angular_momentum_drift\": ");
  json_num(fp, s->angmom_drift);
  fprintf(fp, ",\n  \"steps\": %ld,\n  \"rows\": %ld,\n  \"wall_s\": ", s->steps, s->rows);
  json_num(fp, s->wall_s);
  fprintf(fp, ",\n  \"csv\": \"%s\"\n}\n", s->csv_path);
  if (fclose(fp) != 0)
    return run_fail(err, FMB_ERR_IO, path, "", "error writing the summary%.0s", 0);
  return FMB_OK;
}

void fmb_mission_print_summary(FILE *fp, const fmb_mission *ms, const fmb_mission_summary *s) {
  fprintf(fp, "mission: %s plan, %s profile, %s, moving 0-%g s, %s base, run to %g s\n",
          plan_name(ms), profile_name(ms),
          ms->control == FMB_CONTROL_PRESCRIBED ? "prescribed motion" : "computed torque",
          s->t_lock, ms->base == FMB_BASE_FREE ? "free-floating" : "attitude-held", s->t_end);
  fprintf(fp, "  tip deflection (mm):      during motion   after lock (residual)\n");
  for (int i = 0; i < s->n_tips; i++)
    fprintf(fp, "    %-10s %20.4f %20.4f\n", s->tip_column[i], 1e3 * s->tip_max_motion[i],
            1e3 * s->tip_max_residual[i]);
  fprintf(fp, "  base position change (m):  [%.6g, %.6g, %.6g]  (max excursion %.6g m)\n",
          s->base_pos1[0] - s->base_pos0[0], s->base_pos1[1] - s->base_pos0[1],
          s->base_pos1[2] - s->base_pos0[2], s->base_pos_excursion);
  fprintf(fp, "  base attitude change (deg): [%.6g, %.6g, %.6g]  (max rotation %.6g deg)\n",
          (s->base_euler1[0] - s->base_euler0[0]) * 180 / 3.14159265358979323846,
          (s->base_euler1[1] - s->base_euler0[1]) * 180 / 3.14159265358979323846,
          (s->base_euler1[2] - s->base_euler0[2]) * 180 / 3.14159265358979323846,
          s->base_rot_excursion * 180 / 3.14159265358979323846);
  fprintf(fp, "  peak joint torque (N m), moving / locked:\n   ");
  for (int j = 0; j < s->n_joints; j++)
    fprintf(fp, " %s %.4g/%.4g", s->joint_name[j], s->peak_torque_motion[j],
            s->peak_torque_locked[j]);
  fprintf(fp, "\n");
  if (s->ik_samples)
    fprintf(fp, "  IK: %d samples, max residual %.3g m, %.3g rad\n", s->ik_samples,
            s->ik_max_pos_residual, s->ik_max_rot_residual);
  fprintf(fp, "  task frame vs plan in O1: max %.3g m, %.3g rad\n", s->track_max_pos_error,
          s->track_max_rot_error);
  fprintf(fp, "  momentum drift %.2e, angular momentum drift %.2e (relative)\n", s->momentum_drift,
          s->angmom_drift);
}
