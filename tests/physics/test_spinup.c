/* The Kane-Ryan-Banerjee spin-up (docs/stiffening.md) against an independent, geometrically
 * exact reference: the beam as a chain of N rigid segments joined by rotational springs
 * (the rigid finite element method: springs k = EI/dl at x_j = (j - 1/2) dl, rigid segments
 * between them, the last one dl/2 long), simulated by flexmb itself as a chain of revolute
 * hinges with the springs as input torques -k q. Its convergence in N is shown (10, 20, 40);
 * the modal model with geometric stiffening follows it within 2 % of the peak tip deflection
 * at Omega_s = 4 rad/s, stays bounded at 10 rad/s where the linear model diverges. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "testmodels.h"
#include "testutil.h"

#define L_BEAM 10.0
#define RHO_A 1.2
#define EI 14000.0
#define T_RAMP 15.0
#define DT_OUT 0.05
#define NOUT 601 /* samples of 0.05 s to 30 s */

typedef struct sim {
  const fmb_model *m;
  fmb_signal *accel; /* the hub's prescribed acceleration */
  int hub_iy;
  int n_springs; /* chain: coordinates 1 .. n_springs are the springs' */
  double k;
} sim;

static int chain_springs(double t, const double *state, double *tau, double *wrench, void *user) {
  (void)t, (void)wrench;
  const sim *s = user;
  for (int i = 1; i <= s->n_springs; i++)
    tau[i] = -s->k * state[i];
  return 0;
}

static int hub_motion(double t, const double *state, double *ydd, void *user) {
  (void)state;
  const sim *s = user;
  ydd[s->hub_iy] = fmb_signal_eval(s->accel, t);
  return 0;
}

/* The chain of n segments as a model file (frames at the inboard joints, com at mid-segment). */
static fmb_model *chain_model(int n) {
  char path[64];
  snprintf(path, sizeof path, "spinup_chain_%d.yaml", n);
  FILE *fp = fopen(path, "w");
  if (!fp)
    return NULL;
  double dl = L_BEAM / n;
  fprintf(fp, "format: flexmb-model\nversion: 1\nname: chain\nbodies:\n");
  fprintf(fp, "  - {name: B1, mass: 1, inertia: [1, 1, 1]}\n");
  for (int j = 1; j <= n; j++) {
    double len = j < n ? dl : 0.5 * dl, ms = RHO_A * len, I = ms * len * len / 12.0;
    fprintf(fp,
            "  - {name: S%d, mass: %.17g, com: [%.17g, 0, 0], inertia: [%.17g, %.17g, %.17g]}\n", j,
            ms, 0.5 * len, 1e-6 * I, I, I);
  }
  fprintf(fp, "hinges:\n  - {name: H1, type: revolute, parent: B0, child: B1, coord: q1}\n");
  for (int j = 1; j <= n; j++)
    fprintf(fp,
            "  - {name: J%d, type: revolute, parent: %s%d, child: S%d, p: [%.17g, 0, 0], coord: "
            "j%d}\n",
            j, j == 1 ? "B" : "S", j == 1 ? 1 : j - 1, j, j == 1 ? 0.5 * dl : dl, j);
  fclose(fp);
  fmb_error err;
  fmb_model *m = fmb_model_load(path, &err);
  remove(path);
  return m;
}

/* The lateral tip displacement in the hub frame: the chain's end point (last segment's frame
 * + (dl/2, 0, 0)), or the modal model's tip2_y. */
static double tip_lateral(const sim *s, fmb_data *d, int chain) {
  const fmb_model *m = s->m;
  if (!chain)
    return fmb_data_tip_deflection(m, d, fmb_model_find_body(m, "B2"));
  fmb_outputs out;
  fmb_error err;
  fmb_outputs_eval(m, d, &out, &err);
  double ph[3], Ah[9], pe[3], Ae[9];
  int last = fmb_model_nbody(m) - 1;
  fmb_data_body_pose(d, fmb_model_find_body(m, "B1"), ph, Ah);
  fmb_data_body_pose(d, last, pe, Ae);
  double half = 0.5 * L_BEAM / s->n_springs, tip[3], rel[3];
  for (int r = 0; r < 3; r++)
    tip[r] = pe[r] + Ae[3 * r] * half - ph[r];
  for (int c = 0; c < 3; c++)
    rel[c] = Ah[c] * tip[0] + Ah[3 + c] * tip[1] + Ah[6 + c] * tip[2];
  return rel[1];
}

/* Spin-up to rate over [0, t_end] by Gill steps of dt; tip[] every DT_OUT. 0 on success. */
static int spinup(sim *s, double rate, double t_end, double dt, int chain, double *tip, int *nout) {
  const fmb_model *m = s->m;
  fmb_error err;
  fmb_data *d = fmb_data_create(m, NULL, &err);
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  s->accel = fmb_signal_spinup(rate, T_RAMP, 2);
  int rc = !d || !st || !s->accel;
  s->hub_iy = fmb_model_hinge_yoff(m, 0);
  if (!rc) {
    fmb_data_set_prescribed(d, s->hub_iy, 1);
    if (!chain) /* the beam root held */
      fmb_data_set_prescribed(d, fmb_model_hinge_yoff(m, 1), 1);
    fmb_data_set_prescribe_fn(d, hub_motion, s);
    if (chain)
      fmb_data_set_input(d, chain_springs, s);
  }
  int per = (int)floor(DT_OUT / dt + 0.5), k = 0;
  long nsteps = (long)floor(t_end / dt + 0.5);
  for (long i = 0; !rc && i <= nsteps; i++) {
    if (i % per == 0)
      tip[k++] = tip_lateral(s, d, chain);
    if (i < nsteps && fmb_step(m, d, st, dt, &err) != FMB_OK)
      rc = 1;
  }
  *nout = k;
  fmb_signal_free(s->accel);
  fmb_stepper_free(st);
  fmb_data_free(d);
  return rc;
}

static int chain_spinup(int n, double rate, double t_end, double *tip, int *nout) {
  fmb_model *m = chain_model(n);
  if (!m)
    return 1;
  /* the stiffest spring-segment pair: omega ~ 2 sqrt(k / (m dl^2 / 12)); Gill's limit 2.8/omega */
  double dl = L_BEAM / n, om = 2.0 * sqrt((EI / dl) / (RHO_A * dl * dl * dl / 12.0));
  double dt = DT_OUT / ceil(DT_OUT * om / 2.0);
  sim s = {m, NULL, 0, n, EI / dl};
  int rc = spinup(&s, rate, t_end, dt, 1, tip, nout);
  fmb_model_free(m);
  return rc;
}

/* The reference traces beside the test (for tools/plot_stiffening.sh): t, tip. */
static void write_trace(const char *name, const double *tip, int n) {
  FILE *fp = fopen(name, "w");
  if (!fp)
    return;
  fprintf(fp, "t,tip_y\n");
  for (int i = 0; i < n; i++)
    fprintf(fp, "%.4f,%.17g\n", i * DT_OUT, tip[i]);
  fclose(fp);
}

static double peak_abs(const double *x, int n) {
  double p = 0;
  for (int i = 0; i < n; i++)
    p = fmax(p, fabs(x[i]));
  return p;
}

static double max_diff(const double *x, const double *y, int n) {
  double e = 0;
  for (int i = 0; i < n; i++)
    e = fmax(e, fabs(x[i] - y[i]));
  return e;
}

static double ref40[NOUT];

/* The reference converges: the 20- and 40-segment chains differ by a quarter of the 10-20
 * difference or less (second order), and by less than 0.5 % of the peak. */
static void test_reference_converges(void) {
  static double t10[NOUT], t20[NOUT];
  int n10, n20, n40;
  CHECK(chain_spinup(10, 4.0, 30.0, t10, &n10) == 0);
  CHECK(chain_spinup(20, 4.0, 30.0, t20, &n20) == 0);
  CHECK(chain_spinup(40, 4.0, 30.0, ref40, &n40) == 0);
  CHECK(n10 == NOUT && n20 == NOUT && n40 == NOUT);
  write_trace("spinup_chain10_omega4.csv", t10, n10);
  write_trace("spinup_chain20_omega4.csv", t20, n20);
  write_trace("spinup_chain40_omega4.csv", ref40, n40);
  double peak = peak_abs(ref40, NOUT), e1 = max_diff(t10, t20, NOUT),
         e2 = max_diff(t20, ref40, NOUT);
  printf("chain reference, Omega_s = 4: peak |tip| %.5f m; max |N10 - N20| %.3e, |N20 - N40| "
         "%.3e (ratio %.2f)\n",
         peak, e1, e2, e1 / e2);
  CHECK(peak > 0.3 && peak < 0.5);
  CHECK(e2 < 0.3 * e1);
  CHECK(e2 < 0.005 * peak);
}

static fmb_model *load_modal(int stiffening) {
  return tm_load(stiffening ? "models/krb_beam.yaml" : "models/krb_beam_linear.yaml");
}

/* The modal model with geometric stiffening against the 40-segment chain at Omega_s = 4. */
static void test_spinup_4(void) {
  static double tip[NOUT];
  int n;
  fmb_model *m = load_modal(1);
  CHECK(m != NULL);
  if (!m)
    return;
  sim s = {m, NULL, 0, 0, 0};
  CHECK(spinup(&s, 4.0, 30.0, 0.002, 0, tip, &n) == 0);
  double peak = peak_abs(ref40, NOUT), e = max_diff(tip, ref40, NOUT);
  int imin = 0;
  for (int i = 0; i < NOUT; i++)
    if (ref40[i] < ref40[imin])
      imin = i;
  printf("Omega_s = 4: reference min %.5f m at %.2f s, modal %.5f m; max |modal - ref| %.3e m "
         "= %.2f %% of the peak\n",
         ref40[imin], imin * DT_OUT, tip[imin], e, 100.0 * e / peak);
  CHECK(e < 0.02 * peak);
  CHECK(ref40[imin] < 0); /* the tip lags during the spin-up */
  fmb_model_free(m);
}

/* Omega_s = 10: bounded with stiffening (the chain agrees), divergent without. */
static void test_spinup_10(void) {
  static double tip[NOUT], lin[NOUT], ref[NOUT];
  int n, nl, nr;
  fmb_model *m = load_modal(1), *ml = load_modal(0);
  CHECK(m && ml);
  if (!m || !ml)
    return;
  sim s = {m, NULL, 0, 0, 0}, sl = {ml, NULL, 0, 0, 0};
  CHECK(spinup(&s, 10.0, 30.0, 0.002, 0, tip, &n) == 0);
  CHECK(spinup(&sl, 10.0, 30.0, 0.002, 0, lin, &nl) == 0);
  CHECK(chain_spinup(20, 10.0, 30.0, ref, &nr) == 0);
  write_trace("spinup_chain20_omega10.csv", ref, nr);
  double peak = peak_abs(ref, NOUT), pt = peak_abs(tip, NOUT), late = peak_abs(tip + 400, 201);
  printf("Omega_s = 10: peak |tip| modal %.4f m, chain(20) %.4f m, after 20 s %.4f m; max "
         "|modal - chain| %.3e m; linear model |tip| at 30 s %.3e m\n",
         pt, peak, late, max_diff(tip, ref, NOUT), fabs(lin[NOUT - 1]));
  CHECK(pt < 1.0 && late < 0.05);                /* bounded, and it settles */
  CHECK(max_diff(tip, ref, NOUT) < 0.05 * peak); /* against the 20-segment chain */
  CHECK(!(fabs(lin[NOUT - 1]) < 1e3));           /* the linear model diverges */
  fmb_model_free(m);
  fmb_model_free(ml);
}

int main(void) {
  RUN_CASE(test_reference_converges());
  RUN_CASE(test_spinup_4());
  RUN_CASE(test_spinup_10());
  TEST_MAIN_END();
}
