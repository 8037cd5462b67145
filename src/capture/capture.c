/* The capture event (paper §2, §3.1): the switch from the pre-impact scene to the
 * compounded system and the impulsive map of the state, eq. (1) of flexmb/capture.h:
 *     Z_post ẏ+ = sum_j G_j,post^T P_j,pre.
 * G_j = dV_j/dẏ is obtained column by column from the velocity kinematics with unit rates
 * (V is linear in ẏ at fixed y), Z_post = sum_j G_j^T M_j G_j from the same columns, so the
 * map uses the model's own kinematics and mass matrices and nothing else. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/body_inertia.h"
#include "flexmb/capture.h"
#include "engine/stages.h"
#include "util/vec3.h"

static fmb_status fail(fmb_error *err, fmb_status st, const char *where, const char *fmt,
                       const char *a) {
  if (err) {
    fmb_error_clear(err);
    err->status = st;
    snprintf(err->where, sizeof err->where, "%s", where);
    snprintf(err->msg, sizeof err->msg, fmt, a);
  }
  return st;
}

void fmb_capture_spec_free(fmb_model_spec *s) {
  if (!s)
    return;
  free(s->bodies);
  free(s->hinges);
  free(s);
}

fmb_model_spec *fmb_capture_weld_spec(const fmb_model_spec *pre_spec, const fmb_model *pre,
                                      const fmb_data *dpre, const char *target_body,
                                      const char *gripper_body, const double grip_point[3],
                                      fmb_error *err) {
  if (fmb_data_check_model(pre, dpre, "fmb_capture_weld_spec", err) != FMB_OK)
    return NULL;
  int bt = fmb_model_find_body(pre, target_body), bg = fmb_model_find_body(pre, gripper_body);
  if (bt < 0 || bg < 0) {
    fail(err, FMB_ERR_INPUT, "capture", "no body '%s' in the pre-impact model",
         bt < 0 ? target_body : gripper_body);
    return NULL;
  }
  int hs = -1;
  for (int h = 0; h < pre_spec->n_hinges; h++)
    if (!strcmp(pre_spec->hinges[h].child, target_body))
      hs = h;
  if (hs < 0 || pre_spec->hinges[hs].type != FMB_HINGE_FREE) {
    fail(err, FMB_ERR_INPUT, "capture", "target body '%s' must hang on a free hinge from B0",
         target_body);
    return NULL;
  }
  fmb_model_spec *s = calloc(1, sizeof *s);
  if (s) {
    *s = *pre_spec;
    s->bodies = malloc(sizeof *s->bodies * (size_t)(s->n_bodies > 0 ? s->n_bodies : 1));
    s->hinges = malloc(sizeof *s->hinges * (size_t)(s->n_hinges > 0 ? s->n_hinges : 1));
  }
  if (!s || !s->bodies || !s->hinges) {
    fmb_capture_spec_free(s);
    fail(err, FMB_ERR_NOMEM, "capture", "%s", "out of memory");
    return NULL;
  }
  memcpy(s->bodies, pre_spec->bodies, sizeof *s->bodies * (size_t)s->n_bodies);
  memcpy(s->hinges, pre_spec->hinges, sizeof *s->hinges * (size_t)s->n_hinges);
  snprintf(s->name, sizeof s->name, "%.*s, captured", (int)sizeof s->name - 12, pre_spec->name);
  /* weld: A_t = A_g D0, r_t = r_g + A_g p + A_t a (conventions §3 position recursion) */
  double rg[3], Ag[9], rt[3], At[9], d[3], gp[3];
  fmb_data_body_pose(dpre, bg, rg, Ag);
  fmb_data_body_pose(dpre, bt, rt, At);
  fmb_hinge_spec *h = &s->hinges[hs];
  h->type = FMB_HINGE_FIXED;
  snprintf(h->parent, sizeof h->parent, "%s", gripper_body);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      h->D0[3 * i + j] = Ag[i] * At[j] + Ag[3 + i] * At[3 + j] + Ag[6 + i] * At[6 + j];
  v3_copy(h->p, grip_point);
  m3_mulv(gp, Ag, grip_point);
  v3_sub(d, rt, rg);
  v3_sub(d, d, gp);
  m3_tmulv(h->a, At, d);
  memset(h->coord, 0, sizeof h->coord);
  return s;
}

/* eq. 18 inverted: dPsi = N(Psi)^-1 w, N = [[1,0,sb],[0,ca,-sa cb],[0,sa,ca cb]] */
void fmb_frame_to_free_hinge_coords(const double r[3], const double A[9], const double v[3],
                                    const double w[3], const double *ref, double q[6],
                                    double qd[6]) {
  double e[3];
  fmb_matrix_to_euler_xyz(A, e);
  if (ref) {
    e[0] += 2 * M_PI * round((ref[0] - e[0]) / (2 * M_PI));
    e[2] += 2 * M_PI * round((ref[2] - e[2]) / (2 * M_PI));
  }
  v3_copy(q, r);
  v3_copy(q + 3, e);
  v3_copy(qd, v);
  double ca = cos(e[0]), sa = sin(e[0]), cb = cos(e[1]), sb = sin(e[1]);
  /* rows 2-3: ca db - sa cb dg = w1, sa db + ca cb dg = w2 */
  double db = ca * w[1] + sa * w[2];
  double dg = (-sa * w[1] + ca * w[2]) / cb;
  qd[3] = w[0] - sb * dg;
  qd[4] = db;
  qd[5] = dg;
}

/* Body mass matrices M_j at the positions y (kinematics already run on d). */
static void mass_matrices(const fmb_model *m, fmb_data *d, const double *y) {
  for (int j = 0; j < m->n; j++) {
    const fmb_body *b = &m->body[j];
    fmb_body_moments_t mo;
    mo.Q = d->Qwork;
    fmb_body_moments(b, y + m->hinge[j].yoff + m->hinge[j].nq, &mo);
    fmb_body_mass_matrix(b, d->A + 9 * j, &mo, d->M + m->moff[j]);
  }
}

/* P = M V of body j (dim_j) */
static void body_momentum(const fmb_model *m, const fmb_data *d, int j, const double *V,
                          double *P) {
  const fmb_body *b = &m->body[j];
  const double *M = d->M + m->moff[j];
  for (int r = 0; r < b->dim; r++) {
    P[r] = 0;
    for (int c = 0; c < b->dim; c++)
      P[r] += M[r * b->dim + c] * V[c];
  }
}

static double norm3(const double *v) {
  return sqrt(v3_dot(v, v));
}

/* 1 if pre body k hangs (through any chain) on body root */
static int in_tree(const fmb_model *m, int k, int root) {
  while (k >= 0) {
    if (k == root)
      return 1;
    k = fmb_model_hinge_parent(m, k);
  }
  return 0;
}

fmb_status fmb_capture_map_state(const fmb_model *pre, fmb_data *dpre, const fmb_model *post,
                                 fmb_data *dpost, const char *target_body, const char *gripper_body,
                                 fmb_capture_report *rep, fmb_error *err) {
  fmb_capture_report dummy;
  if (!rep)
    rep = &dummy;
  memset(rep, 0, sizeof *rep);
  fmb_status st = fmb_data_check_model(pre, dpre, "fmb_capture_map_state", err);
  if (st == FMB_OK)
    st = fmb_data_check_model(post, dpost, "fmb_capture_map_state", err);
  if (st != FMB_OK)
    return st;
  int bt = fmb_model_find_body(pre, target_body);
  int gpost = fmb_model_find_body(post, gripper_body),
      gpre = fmb_model_find_body(pre, gripper_body);
  if (bt < 0 || gpost < 0 || gpre < 0)
    return fail(err, FMB_ERR_INPUT, "capture", "target or gripper body '%s' not found",
                bt < 0 ? target_body : gripper_body);
  int ny = post->ny, nvel = post->nvel, npre = pre->n;
  /* --- body map and coordinate map --- */
  int *bmap = malloc(sizeof(int) * (size_t)npre);
  double *J = calloc((size_t)nvel * (size_t)ny, sizeof(double));
  double *Z = calloc((size_t)ny * (size_t)ny + 1, sizeof(double));
  double *rhs = calloc((size_t)ny + 1, sizeof(double));
  double *x = calloc((size_t)ny + 1, sizeof(double));
  double *P = calloc((size_t)nvel + 1, sizeof(double));
  double *yd = calloc((size_t)ny + 1, sizeof(double));
  double *work = calloc((size_t)ny * (size_t)ny + 4 * (size_t)ny + 1, sizeof(double));
  int *iwork = calloc(2 * (size_t)ny + 1, sizeof(int));
  double *Ppre = calloc((size_t)pre->nvel + 1, sizeof(double));
  if (!bmap || !J || !Z || !rhs || !x || !P || !yd || !work || !iwork || !Ppre) {
    st = fail(err, FMB_ERR_NOMEM, "capture", "%s", "out of memory");
    goto done;
  }
  for (int k = 0; k < npre && !st; k++) {
    bmap[k] = k == bt ? gpost : fmb_model_find_body(post, pre->body[k].name);
    if (bmap[k] < 0)
      st = fail(err, FMB_ERR_INPUT, "capture", "pre-impact body '%s' is not in the post model",
                pre->body[k].name);
    else if (post->body[bmap[k]].nmodes != pre->body[k].nmodes && k != bt)
      st = fail(err, FMB_ERR_INPUT, "capture", "body '%s' has different modes before and after",
                pre->body[k].name);
  }
  if (st)
    goto done;
  /* --- pre-impact momenta (kinematics and M of dpre) --- */
  fmb_outputs opre, opost;
  if ((st = fmb_outputs_eval(pre, dpre, &opre, err)))
    goto done;
  for (int k = 0; k < npre; k++)
    body_momentum(pre, dpre, k, dpre->V + pre->body[k].voff, Ppre + pre->body[k].voff);
  /* --- positions by name; the work accumulators carry over --- */
  double *ypost = dpost->state;
  for (int i = 0; i < ny && !st; i++) {
    int ip = fmb_model_find_coord(pre, post->coord_name[i]);
    if (ip < 0)
      st = fail(err, FMB_ERR_INPUT, "capture", "post-impact coordinate '%s' is not in the scene",
                post->coord_name[i]);
    else
      ypost[i] = dpre->state[ip];
  }
  if (st)
    goto done;
  dpost->state[2 * ny] = dpre->state[2 * pre->ny];
  dpost->state[2 * ny + 1] = dpre->state[2 * pre->ny + 1];
  dpost->t = dpre->t;
  /* --- G columns: V(y, e_i) --- */
  for (int i = 0; i < ny && !st; i++) {
    memset(yd, 0, sizeof(double) * (size_t)ny);
    yd[i] = 1.0;
    if ((st = fmb_stage_kinematics(post, dpost, ypost, yd, dpost->t, err)))
      break;
    for (int r = 0; r < nvel; r++)
      J[(size_t)r * ny + i] = dpost->V[r];
  }
  if (st)
    goto done;
  mass_matrices(post, dpost, ypost);
  /* --- position continuity of the bodies present in both models --- */
  for (int k = 0; k < npre; k++) {
    if (k == bt)
      continue;
    int j = bmap[k];
    double e = 0;
    for (int c = 0; c < 3; c++)
      e = fmax(e, fabs(dpre->r[3 * k + c] - dpost->r[3 * j + c]));
    for (int c = 0; c < 9; c++)
      e = fmax(e, fabs(dpre->A[9 * k + c] - dpost->A[9 * j + c]));
    rep->position_error = fmax(rep->position_error, e);
  }
  /* --- P_j: pre momenta gathered on the post bodies, shifted to their origins --- */
  for (int k = 0; k < npre; k++) {
    int j = bmap[k];
    const fmb_body *bk = &pre->body[k], *bj = &post->body[j];
    const double *pk = Ppre + bk->voff;
    double *pj = P + bj->voff;
    if (bj->nmodes > 0) {
      for (int r = 0; r < bj->dim; r++)
        pj[r] += pk[r];
      continue;
    }
    double dr[3], sh[3];
    v3_sub(dr, dpre->r + 3 * k, dpost->r + 3 * j);
    v3_cross(sh, dr, pk);
    for (int c = 0; c < 3; c++) {
      pj[c] += pk[c];
      pj[3 + c] += pk[3 + c] + sh[c];
    }
  }
  /* --- rhs = G^T P, Z = G^T M G (block diagonal M) --- */
  for (int j = 0; j < post->n; j++) {
    const fmb_body *b = &post->body[j];
    const double *M = dpost->M + post->moff[j];
    for (int r = 0; r < b->dim; r++) {
      const double *Jr = J + (size_t)(b->voff + r) * ny;
      for (int i = 0; i < ny; i++)
        rhs[i] += Jr[i] * P[b->voff + r];
      for (int c = 0; c < b->dim; c++) {
        double mrc = M[r * b->dim + c];
        if (mrc == 0)
          continue;
        const double *Jc = J + (size_t)(b->voff + c) * ny;
        for (int i = 0; i < ny; i++) {
          double a = mrc * Jr[i];
          if (a != 0)
            for (int l = 0; l < ny; l++)
              Z[(size_t)i * ny + l] += a * Jc[l];
        }
      }
    }
  }
  int iters = 0;
  if (fmb_solve_gauss(ny, Z, rhs, x, 1e-14, 50, work, iwork, &iters) != FMB_OK &&
      fmb_solve_gauss(ny, Z, rhs, x, 1e-12, 50, work, iwork, &iters) != FMB_OK) {
    st = fail(err, FMB_ERR_NUMERIC, "capture", "%s",
              "the impulsive map's Z_post is singular or refinement did not converge");
    goto done;
  }
  memcpy(dpost->state + ny, x, sizeof(double) * (size_t)ny);
  if ((st = fmb_outputs_eval(post, dpost, &opost, err)))
    goto done;
  /* --- report --- */
  v3_copy(rep->momentum_pre, opre.momentum);
  v3_copy(rep->momentum_post, opost.momentum);
  v3_copy(rep->angmom_pre, opre.angmom);
  v3_copy(rep->angmom_post, opost.angmom);
  double dp[3], dl[3];
  v3_sub(dp, opost.momentum, opre.momentum);
  v3_sub(dl, opost.angmom, opre.angmom);
  rep->momentum_error = norm3(dp) / fmax(fmax(norm3(opre.momentum), opre.momentum_scale), 1e-300);
  rep->angmom_error = norm3(dl) / fmax(fmax(norm3(opre.angmom), opre.angmom_scale), 1e-300);
  rep->energy_pre = opre.energy_kinetic;
  rep->energy_post = opost.energy_kinetic;
  rep->energy_lost = opre.energy_kinetic - opost.energy_kinetic;
  /* reference point of the angular impulse: the gripper body's origin */
  double rg[3], Ag[9];
  fmb_data_body_pose(dpost, gpost, rg, Ag);
  v3_copy(rep->grasp_point, rg);
  /* target tree: change of its momentum (impulse of the grasp on it) */
  for (int k = 0; k < npre; k++) {
    if (!in_tree(pre, k, bt))
      continue;
    const fmb_body *bk = &pre->body[k];
    const double *pk = Ppre + bk->voff;
    double Vk[6], Pk[6], rel[3];
    int j = bmap[k];
    const double *Vj = dpost->V + post->body[j].voff;
    double Pj[64] = {0};
    const double *pnew;
    if (k == bt) { /* rigid motion of the composite at the target's frame */
      double dr[3], wxr[3];
      v3_sub(dr, dpre->r + 3 * k, dpost->r + 3 * j);
      v3_cross(wxr, Vj + 3, dr);
      v3_add(Vk, Vj, wxr);
      v3_copy(Vk + 3, Vj + 3);
      const double *M = dpre->M + pre->moff[k];
      for (int r = 0; r < 6; r++) {
        Pk[r] = 0;
        for (int c = 0; c < 6; c++)
          Pk[r] += M[r * 6 + c] * Vk[c];
      }
      pnew = Pk;
    } else {
      if (post->body[j].dim > 64)
        continue;
      body_momentum(post, dpost, j, Vj, Pj);
      pnew = Pj;
    }
    double L0[3], L1[3];
    v3_sub(rel, dpre->r + 3 * k, rg);
    v3_cross(L0, rel, pk);
    v3_cross(L1, rel, pnew);
    for (int c = 0; c < 3; c++) {
      rep->impulse[c] += pnew[c] - pk[c];
      rep->angular_impulse[c] += (L1[c] + pnew[3 + c]) - (L0[c] + pk[3 + c]);
    }
  }
done:
  free(bmap);
  free(J);
  free(Z);
  free(rhs);
  free(x);
  free(P);
  free(yd);
  free(work);
  free(iwork);
  free(Ppre);
  return st;
}
