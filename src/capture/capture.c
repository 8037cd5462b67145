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
#include "util/errors.h"

fmb_model_spec *fmb_capture_weld_spec(const fmb_model_spec *pre_spec, const fmb_model *pre,
                                      const fmb_data *dpre, const char *target_body,
                                      const char *gripper_body, const double grip_point[3],
                                      fmb_error *err) {
  if (fmbi_data_check_model(pre, dpre, "fmb_capture_weld_spec", err) != FMB_OK)
    return NULL;
  int bt = fmb_model_find_body(pre, target_body), bg = fmb_model_find_body(pre, gripper_body);
  if (bt < 0 || bg < 0) {
    fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "capture", "no body '%s' in the pre-impact model",
               bt < 0 ? target_body : gripper_body);
    return NULL;
  }
  int hs = -1;
  for (int h = 0; h < pre_spec->n_hinges; h++)
    if (!strcmp(pre_spec->hinges[h].child, target_body))
      hs = h;
  if (hs < 0 || pre_spec->hinges[hs].type != FMB_HINGE_FREE) {
    fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "capture",
               "target body '%s' must hang on a free hinge from B0", target_body);
    return NULL;
  }
  fmb_model_spec *s = calloc(1, sizeof *s);
  size_t nb = (size_t)(pre_spec->n_bodies > 0 ? pre_spec->n_bodies : 1);
  size_t nh = (size_t)(pre_spec->n_hinges > 0 ? pre_spec->n_hinges : 1);
  fmb_body_spec *bodies = malloc(sizeof *bodies * nb);
  fmb_hinge_spec *hinges = malloc(sizeof *hinges * nh);
  fmb_geom *geoms = malloc(sizeof *geoms * (size_t)(pre_spec->n_geoms > 0 ? pre_spec->n_geoms : 1));
  /* the files the bodies and hinges came from (a URDF's), for the compiler's messages */
  char(*sources)[FMB_PATH_MAX] =
      malloc(sizeof *sources * (size_t)(pre_spec->n_sources > 0 ? pre_spec->n_sources : 1));
  if (!s || !bodies || !hinges || !geoms || !sources) {
    free(s), free(bodies), free(hinges), free(geoms), free(sources);
    fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "capture", "%s", "out of memory");
    return NULL;
  }
  *s = *pre_spec;
  s->bodies = bodies;
  s->hinges = hinges;
  s->geoms = geoms;
  s->sources = sources;
  s->n_warnings = 0, s->warnings = NULL;   /* the scene's, reported when it was read */
  s->n_actuators = 0, s->actuators = NULL; /* the scene's own: the post-impact model has none */
  if (s->n_sources > 0)
    memcpy(s->sources, pre_spec->sources, sizeof *s->sources * (size_t)s->n_sources);
  if (s->n_geoms > 0)
    memcpy(s->geoms, pre_spec->geoms, sizeof *s->geoms * (size_t)s->n_geoms);
  memcpy(s->bodies, pre_spec->bodies, sizeof *s->bodies * (size_t)s->n_bodies);
  memcpy(s->hinges, pre_spec->hinges, sizeof *s->hinges * (size_t)s->n_hinges);
  for (int i = 0; i < s->n_bodies; i++) /* the modal data are shared: one reference each */
    fmb_modal_ref(s->bodies[i].modal);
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
    const fmbi_body *b = &m->body[j];
    fmbi_body_moments_t mo;
    mo.Q = d->Qwork;
    fmbi_body_moments(b, y + m->hinge[j].qoff + m->hinge[j].npos, &mo);
    fmbi_body_mass_matrix(b, d->A + 9 * j, &mo, d->M + m->moff[j]);
  }
}

/* P = M V of body j (dim_j) */
static void body_momentum(const fmb_model *m, const fmb_data *d, int j, const double *V,
                          double *P) {
  const fmbi_body *b = &m->body[j];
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

/* Workspace of the impulsive map (allocated once per switch). */
typedef struct map_ws {
  int *bmap;   /* [n_pre] post body of each pre body */
  double *J;   /* [nvel][ny] G = dV/dẏ of the post model */
  double *Z;   /* [ny][ny] */
  double *rhs; /* [ny] G^T P */
  double *x;   /* [ny] ẏ+ */
  double *P;   /* [nvel] pre momenta on the post bodies */
  double *yd;  /* [ny] a unit rate */
  double *work;
  int *iwork;
  double *Ppre; /* [nvel_pre] pre momenta of the pre bodies */
} map_ws;

static void map_ws_free(map_ws *w) {
  free(w->bmap), free(w->J), free(w->Z), free(w->rhs), free(w->x), free(w->P), free(w->yd);
  free(w->work), free(w->iwork), free(w->Ppre);
}

static fmb_status map_ws_alloc(map_ws *w, const fmb_model *pre, const fmb_model *post,
                               fmb_error *err) {
  size_t ny = (size_t)post->ny, nvel = (size_t)post->nvel;
  w->bmap = malloc(sizeof(int) * (size_t)pre->n);
  w->J = calloc(nvel * ny, sizeof(double));
  w->Z = calloc(ny * ny + 1, sizeof(double));
  w->rhs = calloc(ny + 1, sizeof(double));
  w->x = calloc(ny + 1, sizeof(double));
  w->P = calloc(nvel + 1, sizeof(double));
  w->yd = calloc(ny + 1, sizeof(double));
  w->work = calloc(ny * ny + 4 * ny + 1, sizeof(double));
  w->iwork = calloc(2 * ny + 1, sizeof(int));
  w->Ppre = calloc((size_t)pre->nvel + 1, sizeof(double));
  if (!w->bmap || !w->J || !w->Z || !w->rhs || !w->x || !w->P || !w->yd || !w->work || !w->iwork ||
      !w->Ppre)
    return fmb_errorf(err, FMB_ERR_NOMEM, NULL, 0, "capture", "%s", "out of memory");
  return FMB_OK;
}

/* Every pre body on a post body of its name; the target on the gripper's composite. */
static fmb_status map_bodies(const fmb_model *pre, const fmb_model *post, int bt, int gpost,
                             int *bmap, fmb_error *err) {
  for (int k = 0; k < pre->n; k++) {
    bmap[k] = k == bt ? gpost : fmb_model_find_body(post, pre->body[k].name);
    if (bmap[k] < 0)
      return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "capture",
                        "pre-impact body '%s' is not in the post model", pre->body[k].name);
    if (post->body[bmap[k]].nmodes != pre->body[k].nmodes && k != bt)
      return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "capture",
                        "body '%s' has different modes before and after", pre->body[k].name);
  }
  return FMB_OK;
}

/* Positions by name; the work accumulators and the time carry over. */
static fmb_status map_positions(const fmb_model *pre, const fmb_data *dpre, const fmb_model *post,
                                fmb_data *dpost, fmb_error *err) {
  int nq = post->nq, ny = post->ny;
  for (int i = 0; i < nq; i++) { /* state names: quaternion hinges map by their quat* names */
    int ip = fmb_model_find_state(pre, post->state_name[i]);
    if (ip < 0 || ip >= pre->nq)
      return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "capture",
                        "post-impact coordinate '%s' is not in the scene", post->state_name[i]);
    dpost->state[i] = dpre->state[ip];
  }
  dpost->state[nq + ny] = dpre->state[pre->nq + pre->ny];
  dpost->state[nq + ny + 1] = dpre->state[pre->nq + pre->ny + 1];
  dpost->t = dpre->t;
  return FMB_OK;
}

/* G column by column: V(y, e_i), the velocity kinematics with unit rates (V is linear in ẏ). */
static fmb_status velocity_jacobian(const fmb_model *post, fmb_data *dpost, map_ws *w,
                                    fmb_error *err) {
  int ny = post->ny;
  for (int i = 0; i < ny; i++) {
    memset(w->yd, 0, sizeof(double) * (size_t)ny);
    w->yd[i] = 1.0;
    fmb_status st = fmbi_stage_kinematics(post, dpost, dpost->state, w->yd, dpost->t, err);
    if (st != FMB_OK)
      return st;
    for (int r = 0; r < post->nvel; r++)
      w->J[(size_t)r * ny + i] = dpost->V[r];
  }
  return FMB_OK;
}

/* Largest pose mismatch of the bodies present in both models (the weld keeps every pose). */
static double position_error(const fmb_model *pre, const fmb_data *dpre, const fmb_data *dpost,
                             int bt, const int *bmap) {
  double err = 0;
  for (int k = 0; k < pre->n; k++) {
    if (k == bt)
      continue;
    int j = bmap[k];
    for (int c = 0; c < 3; c++)
      err = fmax(err, fabs(dpre->r[3 * k + c] - dpost->r[3 * j + c]));
    for (int c = 0; c < 9; c++)
      err = fmax(err, fabs(dpre->A[9 * k + c] - dpost->A[9 * j + c]));
  }
  return err;
}

/* P_j: the pre momenta gathered on the post bodies, shifted to their origins. */
static void gather_momenta(const fmb_model *pre, const fmb_data *dpre, const fmb_model *post,
                           const fmb_data *dpost, const map_ws *w) {
  for (int k = 0; k < pre->n; k++) {
    int j = w->bmap[k];
    const fmbi_body *bk = &pre->body[k], *bj = &post->body[j];
    const double *pk = w->Ppre + bk->voff;
    double *pj = w->P + bj->voff;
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
}

/* rhs = G^T P, Z = G^T M G (block-diagonal M). */
static void assemble_map(const fmb_model *post, const fmb_data *dpost, const map_ws *w) {
  int ny = post->ny;
  for (int j = 0; j < post->n; j++) {
    const fmbi_body *b = &post->body[j];
    const double *M = dpost->M + post->moff[j];
    for (int r = 0; r < b->dim; r++) {
      const double *Jr = w->J + (size_t)(b->voff + r) * ny;
      for (int i = 0; i < ny; i++)
        w->rhs[i] += Jr[i] * w->P[b->voff + r];
      for (int c = 0; c < b->dim; c++) {
        double mrc = M[r * b->dim + c];
        if (mrc == 0)
          continue;
        const double *Jc = w->J + (size_t)(b->voff + c) * ny;
        for (int i = 0; i < ny; i++) {
          double a = mrc * Jr[i];
          if (a != 0)
            for (int l = 0; l < ny; l++)
              w->Z[(size_t)i * ny + l] += a * Jc[l];
        }
      }
    }
  }
}

/* Momentum, angular momentum and kinetic energy before and after. */
static void report_conservation(const fmb_outputs *opre, const fmb_outputs *opost,
                                fmb_capture_report *rep) {
  v3_copy(rep->momentum_pre, opre->momentum);
  v3_copy(rep->momentum_post, opost->momentum);
  v3_copy(rep->angmom_pre, opre->angmom);
  v3_copy(rep->angmom_post, opost->angmom);
  double dp[3], dl[3];
  v3_sub(dp, opost->momentum, opre->momentum);
  v3_sub(dl, opost->angmom, opre->angmom);
  rep->momentum_error = norm3(dp) / fmax(fmax(norm3(opre->momentum), opre->momentum_scale), 1e-300);
  rep->angmom_error = norm3(dl) / fmax(fmax(norm3(opre->angmom), opre->angmom_scale), 1e-300);
  rep->energy_pre = opre->energy_kinetic;
  rep->energy_post = opost->energy_kinetic;
  rep->energy_lost = opre->energy_kinetic - opost->energy_kinetic;
}

/* Momentum of pre body k after the map: for the target, the rigid motion of the composite at
 * the target's frame; for the others, their post body's. 0 if it has too many coordinates. */
static int momentum_after(const fmb_model *pre, const fmb_data *dpre, const fmb_model *post,
                          const fmb_data *dpost, int k, int bt, int j, double Pk[64]) {
  const double *Vj = dpost->V + post->body[j].voff;
  if (k != bt) {
    if (post->body[j].dim > 64)
      return 0;
    memset(Pk, 0, sizeof(double) * 64);
    body_momentum(post, dpost, j, Vj, Pk);
    return 1;
  }
  double dr[3], wxr[3], Vk[6];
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
  return 1;
}

/* The impulse of the grasp on the target tree: the change of its momentum, and of its
 * angular momentum about the gripper body's origin. */
static void target_impulse(const fmb_model *pre, const fmb_data *dpre, const fmb_model *post,
                           const fmb_data *dpost, int bt, int gpost, const map_ws *w,
                           fmb_capture_report *rep) {
  double rg[3], Ag[9];
  fmb_data_body_pose(dpost, gpost, rg, Ag);
  v3_copy(rep->grasp_point, rg);
  for (int k = 0; k < pre->n; k++) {
    if (!in_tree(pre, k, bt))
      continue;
    const double *pk = w->Ppre + pre->body[k].voff;
    double pnew[64], rel[3], L0[3], L1[3];
    if (!momentum_after(pre, dpre, post, dpost, k, bt, w->bmap[k], pnew))
      continue;
    v3_sub(rel, dpre->r + 3 * k, rg);
    v3_cross(L0, rel, pk);
    v3_cross(L1, rel, pnew);
    for (int c = 0; c < 3; c++) {
      rep->impulse[c] += pnew[c] - pk[c];
      rep->angular_impulse[c] += (L1[c] + pnew[3 + c]) - (L0[c] + pk[3 + c]);
    }
  }
}

/* eq. (1) of flexmb/capture.h: Z_post ẏ+ = G_post^T P_pre, solved for ẏ+. */
static fmb_status solve_map(const fmb_model *pre, fmb_data *dpre, const fmb_model *post,
                            fmb_data *dpost, int bt, map_ws *w, fmb_capture_report *rep,
                            fmb_error *err) {
  int ny = post->ny;
  for (int k = 0; k < pre->n; k++)
    body_momentum(pre, dpre, k, dpre->V + pre->body[k].voff, w->Ppre + pre->body[k].voff);
  fmb_status st = map_positions(pre, dpre, post, dpost, err);
  if (st == FMB_OK)
    st = velocity_jacobian(post, dpost, w, err);
  if (st != FMB_OK)
    return st;
  mass_matrices(post, dpost, dpost->state);
  rep->position_error = position_error(pre, dpre, dpost, bt, w->bmap);
  gather_momenta(pre, dpre, post, dpost, w);
  assemble_map(post, dpost, w);
  int iters = 0;
  if (fmb_solve_gauss(ny, w->Z, w->rhs, w->x, 1e-14, 50, w->work, w->iwork, &iters) != FMB_OK &&
      fmb_solve_gauss(ny, w->Z, w->rhs, w->x, 1e-12, 50, w->work, w->iwork, &iters) != FMB_OK)
    return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "capture", "%s",
                      "the impulsive map's Z_post is singular or refinement did not converge");
  memcpy(dpost->state + post->nq, w->x, sizeof(double) * (size_t)ny);
  return FMB_OK;
}

fmb_status fmb_capture_map_state(const fmb_model *pre, fmb_data *dpre, const fmb_model *post,
                                 fmb_data *dpost, const char *target_body, const char *gripper_body,
                                 fmb_capture_report *rep, fmb_error *err) {
  fmb_capture_report dummy;
  if (!rep)
    rep = &dummy;
  memset(rep, 0, sizeof *rep);
  int bt = fmb_model_find_body(pre, target_body);
  int gpost = fmb_model_find_body(post, gripper_body),
      gpre = fmb_model_find_body(pre, gripper_body);
  if (bt < 0 || gpost < 0 || gpre < 0)
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "capture",
                      "target or gripper body '%s' not found", bt < 0 ? target_body : gripper_body);
  map_ws w = {0};
  fmb_outputs opre, opost;
  fmb_status st = fmbi_data_check_model(pre, dpre, "fmb_capture_map_state", err);
  if (st == FMB_OK)
    st = fmbi_data_check_model(post, dpost, "fmb_capture_map_state", err);
  if (st != FMB_OK)
    return st;
  st = map_ws_alloc(&w, pre, post, err);
  if (st == FMB_OK)
    st = map_bodies(pre, post, bt, gpost, w.bmap, err);
  /* pre-impact momenta from the kinematics and M of dpre */
  if (st == FMB_OK)
    st = fmb_outputs_eval(pre, dpre, &opre, err);
  if (st == FMB_OK)
    st = solve_map(pre, dpre, post, dpost, bt, &w, rep, err);
  if (st == FMB_OK)
    st = fmb_outputs_eval(post, dpost, &opost, err);
  if (st == FMB_OK) {
    report_conservation(&opre, &opost, rep);
    target_impulse(pre, dpre, post, dpost, bt, gpost, &w, rep);
  }
  map_ws_free(&w);
  return st;
}
