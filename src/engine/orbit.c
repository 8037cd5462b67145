/* The orbit environment (fmb_options.orbit_mean_motion = n > 0): B0 is the non-rotating frame
 * that falls with a circular reference orbit, its origin on the orbit, z along the orbit
 * normal, the radial direction R(t) = (cos nt, sin nt, 0). To first order in the distance r
 * from the orbit's origin (Hill's tidal field) every mass element feels
 *
 *     g(r, t) = n^2 (3 R R^T - E) r = n^2 G(t) r.
 *
 * Generalized force (Jourdain's principle, eq. 83: the virtual power of the field on the
 * virtual velocities of every mass element, as f_i^o of eq. 87). Node k of body j is at
 * r + A s_k with s_k = s_k0 + Phi_k a (body frame; a rigid body is s = 0), its velocity is
 * L_k V with L_k = [E, -(A s_k)~, A Phi_k], so the body's generalized force is
 *
 *     f_T = sum_k m_k L_k^T n^2 G (r + A s_k).
 *
 * The field is linear in position, so the sum needs the body's mass moments alone, exactly
 * (no truncation beyond the lumped-mass model of conventions §5), with the invariants of
 * model_internal.h and the moments of body_inertia.c (S1 = S0 + Psi a, D = sum m s s^T,
 * J = tr(D) E - D, Q_i = Q0_i + sum_j a_j C_ji, all at the current a):
 *
 *   force at the origin   F   = n^2 G (m r + A S1)
 *   torque about origin   T   = n^2 [ (A S1) x G r + 3 R x (A J A^T R) ]
 *                               (rho = A s_k: sum m rho x G rho = -3 R x (sum m rho rho^T) R
 *                                = 3 R x (J R), as rho x rho = 0 and the second moment is
 *                                tr(J)/2 E - J, whose first term gives R x R = 0)
 *   modal coordinate i    f_i = n^2 [ (A Psi_i) . G r + tr(Gb Q_i) ],
 *                               Gb = A^T G A = 3 Rb Rb^T - E, Rb = A^T R,
 *                               tr(Gb Q_i) = 3 Rb^T Q_i Rb - tr(Q_i).
 *
 * For a rigid body with its frame at the centroid these are the force m n^2 G r_c on the
 * centroid and the gravity-gradient torque 3 n^2 R x (J_c R). The terms kept on a flexible
 * body: every one of f_T, with the first-order modal integrals Psi (sum m Phi) and
 * Q0_i (sum m s0 Phi_i^T: the moment sum m s0 x Phi_i is its axial part) in F, T and f_i, and
 * the second-order ones C_ij (sum m Phi_i Phi_j^T) in J and Q_i: n^2 sum_j a_j tr(Gb C_ji) is
 * the gravity-gradient stiffness on the modal coordinates (with its cross terms a a in J
 * acting on the attitude). Left out: the second-order kinematics of the geometric stiffening
 * (docs/stiffening.md: its moments dS, dJ, and the modal geometric stiffness of the tidal load
 * itself, of order n^2 / omega_k^2 beside the elastic stiffness).
 *
 * Power: the field turns with R(t), so it does work on the system, P = f_T . V summed over
 * the bodies; it enters the input power (work_input), and E_kin + E_el - W_in + W_damp stays
 * constant to the integrator's accuracy. Neither momentum nor energy alone is kept. */
#include <math.h>
#include <string.h>

#include "engine/body_inertia.h"
#include "engine/orbit.h"
#include "util/errors.h"
#include "util/vec3.h"

void fmb_orbit_lvlh(double n, double t, double C[9]) {
  double c = cos(n * t), s = sin(n * t);
  /* columns: x radial R(t), y = z x x (along-track), z the orbit normal */
  C[0] = c, C[1] = -s, C[2] = 0;
  C[3] = s, C[4] = c, C[5] = 0;
  C[6] = 0, C[7] = 0, C[8] = 1;
}

/* G v = 3 R (R . v) - v */
static void tidal(double *out, const double *R, const double *v) {
  double rv = 3.0 * v3_dot(R, v);
  for (int k = 0; k < 3; k++)
    out[k] = rv * R[k] - v[k];
}

void fmbi_orbit_body_force(const fmb_model *m, fmb_data *d, int j, const double R[3], double *f) {
  const fmbi_body *b = &m->body[j];
  const double *A = d->A + 9 * j, *r = d->r + 3 * j;
  double n2 = d->opt.orbit_mean_motion * d->opt.orbit_mean_motion;
  const double *S1 = b->S0, *J = b->J0;
  fmbi_body_moments_t mo;
  if (b->nmodes > 0) {
    mo.Q = d->Qwork;
    fmbi_body_moments(b, d->state + m->hinge[j].qoff + m->hinge[j].npos, &mo);
    S1 = mo.S1, J = mo.J;
  }
  double c[3], mrc[3], Gr[3], Gm[3], Rb[3], JRb[3], JR[3], t1[3], t2[3];
  m3_mulv(c, A, S1); /* A S1: the first moment about the origin, inertial */
  for (int k = 0; k < 3; k++)
    mrc[k] = b->mass * r[k] + c[k];
  tidal(Gm, R, mrc);
  tidal(Gr, R, r);
  m3_tmulv(Rb, A, R);
  m3_mulv(JRb, J, Rb);
  m3_mulv(JR, A, JRb); /* A J A^T R */
  v3_cross(t1, c, Gr);
  v3_cross(t2, R, JR);
  for (int k = 0; k < 3; k++) {
    f[k] = n2 * Gm[k];
    f[3 + k] = n2 * (t1[k] + 3.0 * t2[k]);
  }
  int s = b->nmodes;
  double AtGr[3];
  m3_tmulv(AtGr, A, Gr);
  for (int i = 0; i < s; i++) {
    const double *Qi = mo.Q + 9 * i;
    double psiG = b->Psi[i] * AtGr[0] + b->Psi[s + i] * AtGr[1] + b->Psi[2 * s + i] * AtGr[2];
    double QR[3];
    m3_mulv(QR, Qi, Rb);
    f[6 + i] = n2 * (psiG + 3.0 * v3_dot(Rb, QR) - m3_trace(Qi));
  }
}

void fmbi_orbit_forces(const fmb_model *m, fmb_data *d, double t) {
  double n = d->opt.orbit_mean_motion, R[3] = {cos(n * t), sin(n * t), 0.0}, p = 0;
  double *ft = d->orbit_f;
  for (int j = 0; j < m->n; j++) {
    const fmbi_body *b = &m->body[j];
    double *f = d->f + b->voff;
    const double *V = d->V + b->voff;
    fmbi_orbit_body_force(m, d, j, R, ft);
    for (int r = 0; r < b->dim; r++) {
      f[r] += ft[r];
      p += ft[r] * V[r];
    }
  }
  d->power_orbit = p;
}

/* The system's mass, centroid and inertia about it (B0's axes) at d's kinematics, each
 * flexible body taken at its current deformation. */
static void system_inertia(const fmb_model *m, fmb_data *d, double *mass, double cg[3],
                           double Jc[9]) {
  double M = 0, S[3] = {0, 0, 0}, Jo[9] = {0};
  for (int j = 0; j < m->n; j++) {
    const fmbi_body *b = &m->body[j];
    const double *A = d->A + 9 * j, *r = d->r + 3 * j;
    const double *S1 = b->S0, *Jb = b->J0;
    fmbi_body_moments_t mo;
    if (b->nmodes > 0) {
      mo.Q = d->Qwork;
      fmbi_body_moments(b, d->state + m->hinge[j].qoff + m->hinge[j].npos, &mo);
      S1 = mo.S1, Jb = mo.J;
    }
    double c[3], AJ[9], J[9];
    m3_mulv(c, A, S1);
    m3_mul(AJ, A, Jb);
    m3_mul_bt(J, AJ, A);
    /* inertia about B0's origin: J about the body origin moved by r (first moment c) */
    double rc = v3_dot(r, c), rr = v3_dot(r, r);
    for (int p = 0; p < 3; p++)
      for (int q = 0; q < 3; q++)
        Jo[3 * p + q] += J[3 * p + q] + (p == q ? b->mass * rr + 2.0 * rc : 0.0) -
                         b->mass * r[p] * r[q] - r[p] * c[q] - c[p] * r[q];
    M += b->mass;
    for (int k = 0; k < 3; k++)
      S[k] += b->mass * r[k] + c[k];
  }
  for (int k = 0; k < 3; k++)
    cg[k] = M > 0 ? S[k] / M : 0.0;
  for (int p = 0; p < 3; p++)
    for (int q = 0; q < 3; q++)
      Jc[3 * p + q] = Jo[3 * p + q] - M * ((p == q ? v3_dot(cg, cg) : 0.0) - cg[p] * cg[q]);
  *mass = M;
}

fmb_status fmb_orbit_libration(const fmb_model *m, fmb_data *d, double n, fmb_orbit_info *out,
                               fmb_error *err) {
  memset(out, 0, sizeof *out);
  fmb_status st = fmbi_data_check_model(m, d, "fmb_orbit_libration", err);
  if (st != FMB_OK)
    return st;
  if (!(n > 0) || !isfinite(n))
    return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, "fmb_orbit_libration",
                      "the mean motion must be finite and > 0 (got %g)", n);
  fmb_outputs o;
  if ((st = fmb_outputs_eval(m, d, &o, err)) != FMB_OK) /* the kinematics at d's state */
    return st;
  out->period = 2.0 * 3.14159265358979323846 / n;
  double mass, J[9];
  system_inertia(m, d, &mass, out->centroid, J);
  memcpy(out->inertia, J, sizeof out->inertia);
  /* in-plane principal axes: the 2 x 2 block of the x-y plane (the orbit plane) */
  double a = J[0], bb = J[4], c = J[1], mean = 0.5 * (a + bb);
  double half = sqrt(0.25 * (a - bb) * (a - bb) + c * c);
  out->A = mean - half; /* least in-plane moment: the axis that points radially at rest */
  out->B = mean + half;
  out->C = J[8];
  double scale = fmax(fabs(J[0]) + fabs(J[4]) + fabs(J[8]), 1e-300);
  out->out_of_plane = sqrt(J[2] * J[2] + J[5] * J[5]) / scale;
  out->decoupled = out->out_of_plane <= 1e-9;
  out->pitch_omega = out->C > 0 ? n * sqrt(3.0 * (out->B - out->A) / out->C) : 0.0;
  return FMB_OK;
}
