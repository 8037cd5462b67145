/* The plan of a mission (paper §5.1, §6): joint-space polynomials from the initial to the
 * final joint angles, or the circle of eq. 129-138 for the task frame in O1, solved by the
 * inverse kinematics at samples and interpolated by a cubic spline. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mission/mission_internal.h"
#include "util/errors.h"

void fmbi_mission_plan_eval(fmbi_mission_plan *p, double t) {
  if (p->spline) {
    fmb_spline_eval(p->spline, t, p->q, p->qd, p->qdd);
    return;
  }
  for (int k = 0; k < p->nj; k++)
    fmb_poly_eval(&p->poly[k], t, &p->q[k], &p->qd[k], &p->qdd[k]);
}

/* IK samples along the circle: about every ik_sample_dt, moved onto step boundaries so that
 * the spline's acceleration is linear inside every step, which Gill/RK4 integrate exactly
 * (a kink inside a step costs their order). */
static long circle_samples(const fmb_mission *ms, double dt) {
  long ns = lround(ms->t_move / ms->ik_sample_dt);
  if (ns < 2)
    ns = 2;
  long nmove = lround(ms->t_move / dt);
  if (fabs((double)nmove * dt - ms->t_move) < 1e-9 * ms->t_move && nmove >= 2) {
    long k = ns < nmove ? ns : nmove;
    while (nmove % k != 0)
      k++;
    ns = k;
  }
  return ns;
}

/* eq. 129-138 in O1; the target's orientation stays the initial one R0 (conventions §8). IK
 * at the samples, warm-started, the null-space term pulling toward the configuration that
 * puts the task frame on the circle's start. The joints start at the solution for t = 0. */
static fmb_status plan_circle(fmbi_mission_plan *p, const fmb_mission *ms, fmb_ik *ik,
                              const double *q0, const double R0[9], double dt, double *state0,
                              fmb_mission_summary *sum, fmb_error *err) {
  int nj = p->nj;
  long ns = circle_samples(ms, dt);
  double h = ms->t_move / (double)ns;
  double *samples = malloc(sizeof(double) * (size_t)(nj * (ns + 1)));
  if (!samples)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  double q[FMB_MISSION_MAX_JOINTS], qref[FMB_MISSION_MAX_JOINTS], pd[3];
  fmb_ik_result res;
  memcpy(q, q0, sizeof(double) * (size_t)nj);
  fmb_status st = FMB_OK;
  for (long s = 0; s <= ns && st == FMB_OK; s++) {
    fmb_circle_eval(&ms->circle, h * (double)s, pd, NULL, NULL);
    st = fmb_ik_solve(ik, pd, R0, s == 0 ? q0 : qref, q, &ms->ik, &res, err);
    if (st != FMB_OK) {
      double phi;
      fmb_poly_eval(&ms->circle.phi, h * (double)s, &phi, NULL, NULL);
      fmb_error_append(err, " (circle at t = %.4g s, phi = %.4g deg)", h * (double)s,
                       phi * 180.0 / 3.14159265358979323846);
      fmbi_copy_bounded(err->file, sizeof err->file, ms->file);
      err->line = ms->line;
      break;
    }
    if (s == 0)
      memcpy(qref, q, sizeof(double) * (size_t)nj);
    memcpy(samples + s * nj, q, sizeof(double) * (size_t)nj);
    sum->ik_max_pos_residual = fmax(sum->ik_max_pos_residual, res.pos_residual);
    sum->ik_max_rot_residual = fmax(sum->ik_max_rot_residual, res.rot_residual);
    sum->ik_samples++;
  }
  if (st == FMB_OK && !(p->spline = fmb_spline_create((int)ns + 1, nj, h, samples, NULL, NULL)))
    st = fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, NULL, "out of memory");
  for (int k = 0; k < nj && st == FMB_OK; k++)
    state0[ms->joint_iy[k]] = samples[k];
  free(samples);
  return st;
}

fmb_status fmbi_mission_plan_init(fmbi_mission_plan *p, const fmb_mission *ms, fmb_ik *ik,
                                  double dt, double *state0, fmb_mission_summary *sum,
                                  fmb_error *err) {
  memset(p, 0, sizeof *p);
  p->nj = ms->n_joints;
  double q0[FMB_MISSION_MAX_JOINTS], p0[3], R0[9];
  for (int k = 0; k < p->nj; k++)
    q0[k] = state0[ms->joint_iy[k]];
  fmb_status st = fmb_ik_forward(ik, q0, p0, R0, err);
  if (st != FMB_OK)
    return st;
  if (ms->plan == FMB_PLAN_CIRCLE)
    return plan_circle(p, ms, ik, q0, R0, dt, state0, sum, err);
  for (int k = 0; k < p->nj; k++)
    fmb_poly_init(&p->poly[k], ms->profile, q0[k], ms->q_final[k], ms->t_move);
  return FMB_OK;
}

void fmbi_mission_plan_free(fmbi_mission_plan *p) {
  fmb_spline_free(p->spline);
  p->spline = NULL;
}
