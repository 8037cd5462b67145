/* Flexible bodies in the whole engine: a wing on a very heavy base started in mode
 * k oscillates at omega_k; with zero torques and zero damping a rigid-flexible system
 * conserves energy over 100 s with a drift falling as dt^4; with damping the dissipated
 * energy closes the energy balance. Modal data are generated here (a slender beam along z
 * with mass-orthonormalized bending modes in y). */
#include <math.h>
#include <string.h>

#include "testmodels.h"
#include "testutil.h"

#define NN 40
#define NM 3

static fmb_modal *beam(double len, double mass, double zeta) {
  fmb_modal *md = fmb_modal_alloc(NN, NM);
  for (int k = 0; k < NN; k++) {
    md->node_mass[k] = mass / NN;
    /* node pairs at x = +-0.5: inertia about the wing axis, no torsion coupling */
    md->node_pos[3 * k] = k % 2 ? -0.5 : 0.5;
    md->node_pos[3 * k + 2] = len * (k / 2 + 1.0) / (NN / 2);
  }
  /* shapes z^(i+2) in y, then Gram-Schmidt against the lumped masses */
  for (int i = 0; i < NM; i++) {
    for (int k = 0; k < NN; k++)
      md->phi[(size_t)k * 3 * NM + NM + i] = pow(md->node_pos[3 * k + 2] / len, i + 2);
    for (int j = 0; j <= i; j++) {
      double dot = 0, nrm = 0;
      for (int k = 0; k < NN; k++) {
        double pi = md->phi[(size_t)k * 3 * NM + NM + i], pj = md->phi[(size_t)k * 3 * NM + NM + j];
        dot += md->node_mass[k] * pi * pj;
        nrm += md->node_mass[k] * pi * pi;
      }
      for (int k = 0; k < NN; k++) {
        double *pi = &md->phi[(size_t)k * 3 * NM + NM + i];
        if (j < i)
          *pi -= dot * md->phi[(size_t)k * 3 * NM + NM + j];
        else
          *pi /= sqrt(nrm);
      }
    }
    md->freq_hz[i] = 0.2 * (i + 1) * (i + 1);
    md->zeta[i] = zeta;
  }
  return md;
}

static fmb_model *robot(fmb_modal *md, double base_mass, double base_inertia) {
  fmb_body_spec b[3];
  fmb_hinge_spec h[3];
  memset(b, 0, sizeof b);
  memset(h, 0, sizeof h);
  const char *bn[3] = {"B1", "B2", "B4"};
  for (int i = 0; i < 3; i++) {
    strcpy(b[i].name, bn[i]);
    snprintf(h[i].name, sizeof h[i].name, "H%d", i + 1);
    strcpy(h[i].child, bn[i]);
    strcpy(h[i].parent, i ? "B1" : "B0");
    h[i].D0[0] = h[i].D0[4] = h[i].D0[8] = 1;
    h[i].type = i ? FMB_HINGE_REVOLUTE : FMB_HINGE_FREE;
  }
  b[0].mass = base_mass;
  b[0].inertia[0] = b[0].inertia[4] = b[0].inertia[8] = base_inertia;
  b[1].modal = md;
  b[1].has_tip = 1;
  b[1].tip_point[0] = md->node_pos[3 * (NN - 1)];
  b[1].tip_point[2] = md->node_pos[3 * (NN - 1) + 2];
  b[2].mass = 10; /* a rigid arm link */
  b[2].inertia[0] = 1, b[2].inertia[4] = 2, b[2].inertia[8] = 2.5;
  const double P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0};
  memcpy(h[2].D0, P1, sizeof P1);
  h[1].p[2] = 0.75;
  h[2].p[0] = 0.9, h[2].p[1] = 1.1, h[2].a[2] = 0.5;
  const char *c[6] = {"x1", "y1", "z1", "alpha1", "beta1", "gamma1"};
  for (int k = 0; k < 6; k++)
    strcpy(h[0].coord[k], c[k]);
  strcpy(h[1].coord[0], "q2");
  strcpy(h[2].coord[0], "theta1");
  fmb_model_spec sp;
  memset(&sp, 0, sizeof sp);
  strcpy(sp.file, "test_flexible");
  sp.n_bodies = 3, sp.n_hinges = 3, sp.bodies = b, sp.hinges = h;
  fmb_error err;
  fmb_model *m = fmb_model_compile(&sp, &err);
  if (!m) {
    char buf[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, buf, sizeof buf));
  }
  return m;
}

static void test_modal_frequency(void) {
  fmb_modal *md = beam(8.0, 16.0, 0.0);
  fmb_model *m = robot(md, 1e8, 1e10);
  CHECK(m != NULL);
  if (!m)
    return;
  CHECK(fmb_modal_normalization_error(md) < 1e-12);
  for (int k = 0; k < NM; k++) {
    fmb_data *d = fmb_data_create(m, NULL, NULL);
    fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
    double *s = fmb_data_state(d);
    char nm[16];
    snprintf(nm, sizeof nm, "a2_%d", k + 1);
    int ia = fmb_model_find_coord(m, nm);
    CHECK(ia >= 0);
    s[ia] = 0.01;
    double w = fmb_model_mode_omega(m, 1, k), T = 2 * M_PI / w, h = T / 400;
    int n = 2 * 400;
    fmb_error err;
    double worst = 0, other = 0;
    for (int i = 1; i <= n; i++) {
      if (fmb_step(m, d, st, h, &err) != FMB_OK) {
        CHECK(0);
        break;
      }
      worst = fmax(worst, fabs(s[ia] - 0.01 * cos(w * i * h)));
      for (int q = 0; q < NM; q++)
        if (q != k)
          other = fmax(other, fabs(s[ia - k + q]));
    }
    fprintf(stderr, "mode %d (%.3f Hz): |a - a0 cos(wt)| <= %.2e, other modes <= %.2e\n", k + 1,
            w / (2 * M_PI), worst, other);
    /* the base (1e8 kg, 1e10 kg m^2) still couples at O(m_wing L^2 / I_base) ~ 1e-8 */
    CHECK(worst < 2e-8);
    CHECK(other < 5e-9);
    /* tip deflection is the y row of the tip node's modes */
    CHECK(fabs(fmb_data_tip_deflection(m, d, 1)) > 0);
    fmb_stepper_free(st);
    fmb_data_free(d);
  }
  fmb_model_free(m);
  fmb_modal_free(md);
}

static double energy_drift(const fmb_model *m, double dt, double tf, double *work_err) {
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  double *s = fmb_data_state(d);
  int ny = fmb_model_ny(m);
  const char *init[] = {"dalpha1", "dgamma1", "dq2", "dtheta1", "a2_1", "da2_2"};
  const double val[] = {0.02, -0.03, 0.2, 0.3, 0.05, 0.1};
  for (int k = 0; k < 6; k++) {
    const char *nm = init[k][0] == 'd' ? init[k] + 1 : init[k];
    int iy = fmb_model_find_coord(m, nm);
    s[init[k][0] == 'd' ? ny + iy : iy] = val[k];
  }
  fmb_outputs o;
  fmb_error err;
  fmb_outputs_eval(m, d, &o, &err);
  double e0 = o.energy_kinetic + o.energy_elastic, worst = 0, wworst = 0;
  int n = (int)lround(tf / dt);
  for (int i = 0; i < n; i++) {
    if (fmb_step(m, d, st, dt, &err) != FMB_OK) {
      CHECK(0);
      break;
    }
    fmb_outputs_eval(m, d, &o, &err);
    double e = o.energy_kinetic + o.energy_elastic;
    worst = fmax(worst, fabs(e - e0) / e0);
    wworst = fmax(wworst, fabs(e - e0 - o.work_input + o.work_damping) / e0);
  }
  *work_err = wworst;
  fmb_stepper_free(st);
  fmb_data_free(d);
  return worst;
}

static void test_energy(void) {
  fmb_modal *md = beam(8.0, 16.0, 0.0);
  fmb_model *m = robot(md, 200, 20);
  CHECK(m != NULL);
  if (m) {
    double w1, w2;
    double e1 = energy_drift(m, 0.004, 100, &w1), e2 = energy_drift(m, 0.002, 100, &w2);
    fprintf(stderr, "undamped, 100 s: energy drift %.2e (dt 0.004), %.2e (dt 0.002), ratio %.1f\n",
            e1, e2, e1 / e2);
    CHECK(e2 < 1e-8);
    CHECK(e1 / e2 > 12);
    fmb_model_free(m);
  }
  fmb_modal_free(md);
  /* damped: the energy dissipated by C da closes the balance */
  md = beam(8.0, 16.0, 0.05);
  m = robot(md, 200, 20);
  if (m) {
    double wb, e = energy_drift(m, 0.002, 20, &wb);
    fprintf(stderr, "damped, 20 s: energy lost %.2e, balance error %.2e\n", e, wb);
    CHECK(e > 1e-3);
    CHECK(wb < 1e-9);
    fmb_model_free(m);
  }
  fmb_modal_free(md);
}

int main(void) {
  RUN_CASE(test_modal_frequency());
  RUN_CASE(test_energy());
  TEST_MAIN_END();
}
