/* Contact force laws and their wrenches on the bodies of a model.
 *
 * Normal force, with penetration depth d > 0 and penetration rate dd (> 0 closing):
 *   Hunt-Crossley   F_n = k d^n (1 + 3/2 alpha dd)   (K. H. Hunt, F. R. E. Crossley, J. Appl.
 *                   Mech. 42, 1975: the damping vanishes with the depth, so the force starts
 *                   and ends at zero; restitution ~ 1 - alpha v0 for an impact at v0)
 *   spring-damper   F_n = k d + c dd
 * both clamped at zero, so the contact never pulls. Friction: regularized Coulomb,
 *   F_t = -mu F_n tanh(|v_t| / v_s) v_t / |v_t|,
 * smooth so that a fixed-step Runge-Kutta sees a Lipschitz right-hand side.
 *
 * A force F on body b at the inertial point c enters the input callback's wrench as
 * [F; (c - r_b) x F] about b's origin r_b; the equal and opposite force goes on body a at the
 * same point, so a contact pair never changes the total linear or angular momentum. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexmb/collision.h"
#include "engine/model_internal.h"
#include "util/vec3.h"
#include "util/errors.h"

void fmb_contact_law_default(fmb_contact_law *law) {
  memset(law, 0, sizeof *law);
  law->kind = FMB_CONTACT_HUNT_CROSSLEY;
  law->stiffness = 1e5;
  law->exponent = 1.5;
  law->damping = 0.2;
  law->friction = 0;
  law->slip_velocity = 1e-3;
}

fmb_status fmb_contact_law_validate(const fmb_contact_law *law, fmb_error *err) {
  const char *msg = NULL;
  if (law->kind != FMB_CONTACT_HUNT_CROSSLEY && law->kind != FMB_CONTACT_SPRING_DAMPER)
    msg = "unknown contact law";
  else if (!isfinite(law->stiffness) || !(law->stiffness > 0))
    msg = "contact stiffness must be finite and > 0";
  else if (law->kind == FMB_CONTACT_HUNT_CROSSLEY &&
           (!isfinite(law->exponent) || !(law->exponent >= 1)))
    msg = "Hunt-Crossley exponent must be >= 1 (1.5 for Hertz contact)";
  else if (!isfinite(law->damping) || law->damping < 0)
    msg = "contact damping must be finite and >= 0";
  else if (!isfinite(law->friction) || law->friction < 0)
    msg = "friction coefficient must be finite and >= 0";
  else if (law->friction > 0 && (!isfinite(law->slip_velocity) || !(law->slip_velocity > 0)))
    msg = "slip_velocity must be finite and > 0 when there is friction";
  if (!msg)
    return FMB_OK;
  return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "contact", "%s", msg);
}

double fmb_contact_normal_force(const fmb_contact_law *law, double depth, double depth_rate) {
  if (!(depth > 0))
    return 0.0;
  double f;
  if (law->kind == FMB_CONTACT_HUNT_CROSSLEY)
    f = law->stiffness * pow(depth, law->exponent) * (1.0 + 1.5 * law->damping * depth_rate);
  else
    f = law->stiffness * depth + law->damping * depth_rate;
  return f > 0 ? f : 0.0;
}

void fmb_contact_force(const fmb_contact_law *law, const fmb_proximity *p, const double v_rel[3],
                       double F[3], double *fn_out, double *ft_out) {
  v3_set(F, 0, 0, 0);
  double fn = 0, ft = 0;
  if (p->intersecting && p->distance < 0) {
    const double *n = p->normal;
    double vn = v3_dot(v_rel, n); /* b moving along +n relative to a: separating */
    fn = fmb_contact_normal_force(law, -p->distance, -vn);
    v3_axpy(F, fn, n);
    if (law->friction > 0 && fn > 0) {
      double vt[3];
      v3_copy(vt, v_rel);
      v3_axpy(vt, -vn, n);
      double s = sqrt(v3_dot(vt, vt));
      if (s > 0) {
        ft = law->friction * fn * tanh(s / law->slip_velocity);
        v3_axpy(F, -ft / s, vt);
      }
    }
  }
  if (fn_out)
    *fn_out = fn;
  if (ft_out)
    *ft_out = ft;
}

void fmb_data_point_velocity(const fmb_model *m, const fmb_data *d, int body, const double x[3],
                             double v[3]) {
  if (d->m != m) {
    v3_set(v, NAN, NAN, NAN);
    return;
  }
  if (body < 0 || body >= m->n) {
    v3_set(v, 0, 0, 0);
    return;
  }
  const double *V = d->V + m->body[body].voff;
  double rc[3], wxr[3];
  v3_sub(rc, x, d->r + 3 * body);
  v3_cross(wxr, V + 3, rc);
  v3_add(v, V, wxr);
}

static void body_pose(const fmb_model *m, const fmb_data *d, int body, double p[3], double A[9]) {
  if (body < 0 || body >= m->n) {
    v3_set(p, 0, 0, 0);
    m3_identity(A);
    return;
  }
  v3_copy(p, d->r + 3 * body);
  memcpy(A, d->A + 9 * body, 9 * sizeof(double));
}

/* wrench[6 b] += [F; (c - r_b) x F] */
static void add_wrench(const fmb_model *m, const fmb_data *d, int body, const double c[3],
                       const double F[3], double *wrench) {
  if (body < 0 || body >= m->n)
    return;
  double rc[3], tq[3];
  v3_sub(rc, c, d->r + 3 * body);
  v3_cross(tq, rc, F);
  double *w = wrench + 6 * body;
  for (int k = 0; k < 3; k++) {
    w[k] += F[k];
    w[3 + k] += tq[k];
  }
}

fmb_status fmb_contact_pair_eval(const fmb_model *m, const fmb_data *d, const fmb_contact_pair *c,
                                 const fmb_ccd_options *opt, double *wrench,
                                 fmb_contact_result *res, fmb_error *err) {
  fmb_contact_result local;
  if (!res)
    res = &local;
  memset(res, 0, sizeof *res);
  fmb_status st = fmbi_data_check_model(m, d, "fmb_contact_pair_eval", err);
  if (st != FMB_OK)
    return st;
  double pa[3], Aa[9], pb[3], Ab[9];
  body_pose(m, d, c->body_a, pa, Aa);
  body_pose(m, d, c->body_b, pb, Ab);
  fmb_placed_shape sa, sb;
  fmb_shape_place(c->shape_a, pa, Aa, &sa);
  fmb_shape_place(c->shape_b, pb, Ab, &sb);
  st = fmb_shape_proximity(&sa, &sb, opt, &res->prox, err);
  if (st != FMB_OK || !res->prox.intersecting)
    return st;
  double va[3], vb[3], vrel[3];
  fmb_data_point_velocity(m, d, c->body_a, res->prox.point, va);
  fmb_data_point_velocity(m, d, c->body_b, res->prox.point, vb);
  v3_sub(vrel, vb, va);
  fmb_contact_force(&c->law, &res->prox, vrel, res->force_b, &res->fn, &res->ft);
  if (wrench) {
    double Fa[3];
    v3_scale(Fa, res->force_b, -1.0);
    add_wrench(m, d, c->body_b, res->prox.point, res->force_b, wrench);
    add_wrench(m, d, c->body_a, res->prox.point, Fa, wrench);
  }
  return FMB_OK;
}
