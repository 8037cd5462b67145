/* The plate tool's geometric stiffness (src/fe/fe_plate_geometric.c): a long narrow cantilever
 * plate (aspect ratio 25, Poisson 0, so that it bends as a beam) spun about the axis through
 * its root along the plate normal y. Its first flapwise frequency with the stiffening against
 * the Southwell relation omega^2 = omega_0^2 + 1.1932 Omega^2 (docs/stiffening.md), and its
 * modal K_G against the beam generator's for the same beam. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexmb/fe.h"
#include "flexmb/files.h"
#include "io/modal_geometric.h"
#include "testutil.h"

void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w,
            double *work, const int *lwork, int *info);

/* L = 10 m, w = 0.4 m, t = 0.02 m: rho A = 1.2 kg/m, EI = 14000 N m^2 (the shipped beam's) */
enum { NM = 5 };
static const double PL = 10.0, PW = 0.4, PT = 0.02, RHO = 150.0, E = 5.25e10;

static fmb_modal *plate_modal(int mirror, fmb_fe_modes **rout) {
  fmb_fe_plate p;
  fmb_fe_plate_default(&p);
  p.length = PL, p.width = PW, p.thickness = PT, p.density = RHO, p.youngs = E, p.poisson = 0.0;
  p.nx = 4, p.nz = 100;
  fmb_fe_options o;
  fmb_fe_options_default(&o);
  o.n_modes = NM;
  fmb_error err;
  memset(&err, 0, sizeof err);
  fmb_fe_modes *r = NULL;
  fmb_modal *md = NULL;
  const double hinge[3] = {0, 0, 0}, tip[3] = {0, 0, PL};
  if (fmb_fe_solve(&p, &o, &r, &err) != FMB_OK ||
      fmb_fe_to_modal_attach(r, hinge, NULL, 1, tip, mirror, &md, &err) != FMB_OK ||
      fmb_fe_plate_geometric(&p, r, mirror, md, &err) != FMB_OK) {
    fprintf(stderr, "plate: %s: %s\n", err.where, err.msg);
    fmb_fe_modes_free(r);
    fmb_modal_free(md);
    return NULL;
  }
  *rout = r;
  return md;
}

/* the lowest eigenvalue of diag(omega^2) + Om^2 K (s x s) */
static double lowest(const fmb_modal *md, const double *K, double Om) {
  int s = md->n_modes, info, lwork = 64;
  double A[NM * NM], w[NM], work[64];
  for (int i = 0; i < s * s; i++)
    A[i] = Om * Om * K[i];
  for (int i = 0; i < s; i++)
    A[i * s + i] += pow(2 * M_PI * md->freq_hz[i], 2);
  dsyev_("N", "U", &s, A, &s, w, work, &lwork, &info);
  return info ? NAN : w[0];
}

/* modal K_G of the spin about y: the Southwell coefficient and the spinning frequency at
 * Omega = 3 sqrt(EI / (rho A L^4)) within 1 % of the Southwell relation; the block of the
 * mirrored plate (--mirror z) the one the loader makes when it mirrors a body (the load cases
 * odd under z -> -z change sign); no block for a free plate */
static void test_southwell(void) {
  fmb_fe_modes *r = NULL, *r2 = NULL;
  fmb_modal *md = plate_modal(0, &r), *mm = plate_modal(1, &r2);
  CHECK(md && mm);
  if (!md || !mm)
    return;
  CHECK(r->type[0] == FMB_FE_MODE_BENDING && md->n_kg == FMB_MODAL_KG_INERTIAL + 3);
  const double *Ky = md->kg + 1 * NM * NM;
  double Om = 3.0 * sqrt(14000.0 / (1.2 * pow(PL, 4))), w0 = 2 * M_PI * md->freq_hz[0];
  double w = sqrt(lowest(md, Ky, Om)), ws = sqrt(w0 * w0 + 1.1932 * Om * Om);
  printf("plate: f0 = %.5f Hz, K_G[w_y^2]_11 = %.5f (Southwell 1.1932); at Omega = %.4f rad/s "
         "omega = %.5f, Southwell %.5f (%+.3f %%)\n",
         md->freq_hz[0], Ky[0], Om, w, ws, 100 * (w / ws - 1));
  CHECK(fabs(Ky[0] / 1.1932 - 1) < 0.01);
  CHECK(fabs(w / ws - 1) < 0.01);
  double ky0 = Ky[0];
  fmbi_modal_mirror_geometric(md);
  for (size_t i = 0; i < (size_t)md->n_kg * NM * NM; i++)
    CHECK(fabs(mm->kg[i] - md->kg[i]) <= 1e-9 * fabs(ky0));
  fmb_fe_plate p;
  fmb_fe_plate_default(&p);
  p.length = PL, p.width = PW, p.thickness = PT, p.density = RHO, p.youngs = E, p.nx = 4;
  p.nz = 100, p.bc = FMB_FE_BC_FREE;
  fmb_error err;
  CHECK(fmb_fe_plate_geometric(&p, r, 0, md, &err) == FMB_ERR_INPUT);
  fmb_modal_free(md), fmb_modal_free(mm);
  fmb_fe_modes_free(r), fmb_fe_modes_free(r2);
}

/* the same beam from the beam generator (along x; plate y -> beam y, plate x -> beam z, plate
 * z -> beam x): the spin about y and the axial acceleration, every entry of the 5 x 5
 * matrices (up to the modes' signs) within 2 % of the largest */
static void test_against_beam(void) {
  fmb_fe_modes *r = NULL;
  fmb_modal *md = plate_modal(0, &r);
  fmb_fe_beam b;
  fmb_fe_beam_default(&b);
  b.length = PL, b.mass_per_length = RHO * PW * PT, b.ei_z = E * PW * pow(PT, 3) / 12;
  b.ei_y = E * PT * pow(PW, 3) / 12, b.ea = E * PW * PT, b.gj = E / 2 * PW * pow(PT, 3) / 3;
  b.n_elements = 100, b.n_modes = NM;
  fmb_modal *mb = NULL;
  fmb_error err;
  CHECK(fmb_fe_beam_modal(&b, &mb, &err) == FMB_OK);
  CHECK(md != NULL);
  if (!md || !mb)
    return;
  const int cases[2][2] = {{1, 1}, {11, 9}}; /* plate case, beam case */
  for (int c = 0; c < 2; c++) {
    const double *Kp = md->kg + cases[c][0] * NM * NM, *Kb = mb->kg + cases[c][1] * NM * NM;
    double big = 0, worst = 0;
    for (int i = 0; i < NM * NM; i++)
      big = fmax(big, fabs(Kb[i]));
    for (int i = 0; i < NM * NM; i++)
      worst = fmax(worst, fabs(fabs(Kp[i]) - fabs(Kb[i])) / big);
    printf("case %d: plate K_11 %.5f, beam %.5f; worst entry difference %.3f %% of the largest\n",
           cases[c][0], Kp[0], Kb[0], 100 * worst);
    CHECK(worst < 0.02);
  }
  for (int i = 0; i < NM; i++)
    printf("mode %d: plate %.5f Hz (%s), beam %.5f Hz\n", i + 1, md->freq_hz[i],
           fmb_fe_mode_type_name(r->type[i]), mb->freq_hz[i]);
  fmb_modal_free(md), fmb_modal_free(mb);
  fmb_fe_modes_free(r);
}

int main(void) {
  RUN_CASE(test_southwell());
  RUN_CASE(test_against_beam());
  TEST_MAIN_END();
}
