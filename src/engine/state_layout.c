/* The state's layout where it differs between the attitude forms of a free hinge (conventions
 * §3): positions y (nq) and rates ẏ (ny), a quaternion hinge holding 7 positions for its 6
 * rates. Conversions from the paper's Euler form and from a frame, and the normalization of
 * the quaternions after a step. */
#include <math.h>
#include <string.h>

#include "engine/model_internal.h"
#include "util/vec3.h"

/* eq. 18 inverted: dPsi = N(Psi)^-1 w, N = [[1,0,sb],[0,ca,-sa cb],[0,sa,ca cb]] */
static void euler_rates(const double e[3], const double w[3], double de[3]) {
  double ca = cos(e[0]), sa = sin(e[0]), cb = cos(e[1]), sb = sin(e[1]);
  /* rows 2-3: ca db - sa cb dg = w1, sa db + ca cb dg = w2 */
  double db = ca * w[1] + sa * w[2];
  double dg = (-sa * w[1] + ca * w[2]) / cb;
  de[0] = w[0] - sb * dg;
  de[1] = db;
  de[2] = dg;
}

void fmb_state_set_free_hinge(const fmb_model *m, double *state, int j, const double r[3],
                              const double A[9], const double v[3], const double w[3],
                              const double *ref) {
  if (j < 0 || j >= m->n || m->hinge[j].type != FMB_HINGE_FREE)
    return; /* not a free hinge: nothing to write (flexmb.h) */
  const fmbi_hinge *h = &m->hinge[j];
  double *q = state + h->qoff, *qd = state + m->nq + h->yoff;
  v3_copy(q, r);
  v3_copy(qd, v);
  if (h->attitude == FMB_ATTITUDE_QUATERNION) {
    fmb_matrix_to_quat(A, q + 3);
    v3_copy(qd + 3, w);
    return;
  }
  double e[3];
  fmb_matrix_to_euler_xyz(A, e);
  if (ref) {
    e[0] += 2 * M_PI * round((ref[0] - e[0]) / (2 * M_PI));
    e[2] += 2 * M_PI * round((ref[2] - e[2]) / (2 * M_PI));
  }
  v3_copy(q + 3, e);
  euler_rates(e, w, qd + 3);
}

void fmb_state_from_euler_form(const fmb_model *m, const double *y, const double *yd,
                               double *state) {
  int nq = m->nq, ny = m->ny;
  for (int i = 0; i < ny; i++) {
    if (m->qidx[i] >= 0)
      state[m->qidx[i]] = y[i];
    state[nq + i] = yd[i];
  }
  state[nq + ny] = state[nq + ny + 1] = 0.0;
  for (int j = 0; j < m->n; j++) {
    const fmbi_hinge *h = &m->hinge[j];
    if (h->attitude != FMB_ATTITUDE_QUATERNION)
      continue;
    const double *e = y + h->yoff + 3, *de = yd + h->yoff + 3;
    double A[9];
    fmb_euler_xyz_to_matrix(e, A);
    fmb_matrix_to_quat(A, state + h->qoff + 3);
    /* omega = N(Psi) dPsi (eq. 18) */
    double ca = cos(e[0]), sa = sin(e[0]), cb = cos(e[1]), sb = sin(e[1]);
    double *w = state + nq + h->yoff + 3;
    w[0] = de[0] + sb * de[2];
    w[1] = ca * de[1] - sa * cb * de[2];
    w[2] = sa * de[1] + ca * cb * de[2];
  }
}

double fmb_state_normalize_quats(const fmb_model *m, double *state) {
  double drift = 0.0;
  for (int j = 0; m->nquat > 0 && j < m->n; j++) {
    const fmbi_hinge *h = &m->hinge[j];
    if (h->attitude != FMB_ATTITUDE_QUATERNION)
      continue;
    double *q = state + h->qoff + 3;
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(n > 0.0) || !isfinite(n)) {
      if (n == 0.0) {
        q[0] = 1.0, q[1] = q[2] = q[3] = 0.0;
        drift = fmax(drift, 1.0);
      }
      continue; /* non-finite: left for the caller's finiteness check */
    }
    drift = fmax(drift, fabs(n - 1.0));
    for (int k = 0; k < 4; k++)
      q[k] /= n;
  }
  return drift;
}
