/* The shipped wing modal files (models/wings/, tools/gen_wing_modes.sh) and the rounding floor
 * of their modes (docs/fe_modal.md §2).
 *
 * The floor is measured, not assumed: the plate is solved once as it is and three times with
 * every stored entry of K changed by one part in 2^52 with a pseudo-random sign
 * (fmbi_fe_pencil_perturb), the scale at which any other assembly of the same matrices (another
 * element formula, another summation order) differs from this one. What moves under that
 * perturbation is the floor: no eigensolver can make two assemblies agree closer than it.
 * The same plate with the eigensolver tightened (tolerance 1e-13, a basis cap of 400, block 6)
 * shows that the solver's own error is far below it.
 *
 * Then `flexmb modal` regenerates every shipped wing with the command gen_wing_modes.sh records,
 * and the file must be the shipped one within FLOOR_MULT times the measured floor of each mode
 * (frequencies relative, shapes relative to the mode's largest entry), the nodes and their
 * masses to a few units of rounding. */
#include <float.h>
#include <stdlib.h>

#include "fe/fe_internal.h"
#include "flexmb/files.h"
#include "fe_test.h"

#ifndef FLEXMB_CLI
#error "FLEXMB_CLI: the flexmb command under test"
#endif

#define N_SEEDS 4
#define FLOOR_MULT 4.0 /* a regeneration may move a mode by this many times its floor */

/* a shipped file and the plate of its command (root clamped, Poisson 0.3) */
typedef struct wing_case {
  const char *file; /* under models/ */
  double length, width, thickness, density, youngs, damping;
  int nx, nz, n_modes;
} wing_case;

static const wing_case wings[] = {
    {"wings/robot_wing", 8.88, 2.33, 0.025, 30, 8e9, 0, 16, 64, 5},
    {"wings/target_wing", 16.262, 2.29, 0.025, 30, 8e9, 0, 16, 112, 5},
    {"wings/robot_wing_10modes", 8.88, 2.33, 0.025, 30, 8e9, 0, 16, 64, 10},
    {"wings/target_wing_10modes", 16.262, 2.29, 0.025, 30, 8e9, 0, 16, 112, 10},
    /* the own-spacecraft example's panel (docs/own_spacecraft.md) */
    {"examples/wings/panel", 6, 2, 0.02, 120, 30e9, 0.005, 8, 24, 4}};

static void wing_plate(const wing_case *w, fmb_fe_plate *p) {
  fmb_fe_plate_default(p);
  p->length = w->length, p->width = w->width, p->thickness = w->thickness;
  p->density = w->density, p->youngs = w->youngs, p->poisson = 0.3;
  p->nx = w->nx, p->nz = w->nz, p->bc = FMB_FE_BC_ROOT_CLAMPED;
}

static fmb_fe_modes *solve(const wing_case *w, const fmb_fe_options *o, double k_rel,
                           unsigned long long seed) {
  fmb_fe_plate p;
  wing_plate(w, &p);
  fmb_error err;
  memset(&err, 0, sizeof err);
  fmb_fe_modes *r = NULL;
  if (fmbi_fe_solve_perturbed(&p, o, k_rel, seed, &r, &err) != FMB_OK)
    fprintf(stderr, "solve failed: %s: %s\n", err.where, err.msg);
  return r;
}

/* The largest translation of mode i of b, and the largest difference of a's mode i from it
 * (a's sign aligned with b's) */
static double shape_diff(const fmb_fe_modes *a, const fmb_fe_modes *b, int i) {
  size_t n = (size_t)a->n_nodes * 5;
  const double *x = a->shape + (size_t)i * n, *y = b->shape + (size_t)i * n;
  double dot = 0.0, big = 0.0, d = 0.0;
  for (size_t k = 0; k < n; k++)
    if (k % 5 < 3)
      dot += x[k] * y[k];
  double sg = dot < 0 ? -1.0 : 1.0;
  for (size_t k = 0; k < n; k++)
    if (k % 5 < 3) {
      big = fmax(big, fabs(y[k]));
      d = fmax(d, fabs(sg * x[k] - y[k]));
    }
  return d / big;
}

/* The floor of each mode: the largest change of frequency and shape under N_SEEDS one-bit
 * perturbations of K */
static int measure_floor(const wing_case *w, double *ff, double *fs) {
  fmb_fe_options o;
  fmb_fe_options_default(&o);
  o.n_modes = w->n_modes;
  fmb_fe_modes *r0 = solve(w, &o, 0.0, 0);
  CHECK(r0 != NULL);
  if (!r0)
    return -1;
  for (int i = 0; i < w->n_modes; i++)
    ff[i] = fs[i] = 0.0;
  for (int s = 0; s < N_SEEDS; s++) {
    fmb_fe_modes *r = solve(w, &o, DBL_EPSILON, 0x5eedULL + 7919ULL * (unsigned long long)s);
    CHECK(r != NULL);
    for (int i = 0; r && i < w->n_modes; i++) {
      ff[i] = fmax(ff[i], fabs(r->freq_hz[i] / r0->freq_hz[i] - 1.0));
      fs[i] = fmax(fs[i], shape_diff(r, r0, i));
    }
    fmb_fe_modes_free(r);
  }
  /* the eigensolver tightened on the same K */
  o.tol = 1e-13, o.max_basis = 400, o.block_size = 6;
  fmb_fe_modes *rt = solve(w, &o, 0.0, 0);
  CHECK(rt != NULL);
  for (int i = 0; rt && i < w->n_modes; i++) {
    double dt = fabs(rt->freq_hz[i] / r0->freq_hz[i] - 1.0), st = shape_diff(rt, r0, i);
    printf("%-26s mode %2d: %.15g Hz; one-bit K: frequency %.1e, shape %.1e; tightened solver: "
           "%.1e, %.1e; residual floor %.1e\n",
           w->file, i + 1, r0->freq_hz[i], ff[i], fs[i], dt, st, r0->residual_floor[i]);
    /* the tightened solver moves the modes within the floor: it cannot gain more */
    CHECK(dt <= FLOOR_MULT * ff[i] && st <= FLOOR_MULT * fs[i]);
  }
  fmb_fe_modes_free(rt);
  fmb_fe_modes_free(r0);
  return 0;
}

static fmb_modal *load(const char *path) {
  fmb_modal_load_options lo;
  fmb_modal_load_options_default(&lo);
  fmb_error err;
  memset(&err, 0, sizeof err);
  fmb_modal *md = fmb_modal_load(path, &lo, &err);
  if (!md)
    fprintf(stderr, "%s: %s\n", path, err.msg);
  return md;
}

/* The shipped file regenerated by its command: within the floor, mode by mode */
static void regenerate(const wing_case *w) {
  double ff[10], fs[10];
  if (measure_floor(w, ff, fs))
    return;
  fmb_fe_plate p;
  wing_plate(w, &p);
  char cmd[1024], shipped[600], out[300];
  snprintf(out, sizeof out, "fe_wings_%s.yaml", strrchr(w->file, '/') + 1);
  snprintf(cmd, sizeof cmd,
           "'%s' modal --length %.17g --width %.17g --thickness %.17g --density %.17g --youngs "
           "%.17g --poisson 0.3 --mesh %dx%d --bc root-clamped --modes %d --damping %.17g "
           "--hinge 0,0,0 --quiet -o %s",
           FLEXMB_CLI, p.length, p.width, p.thickness, p.density, p.youngs, w->nx, w->nz,
           w->n_modes, w->damping, out);
  CHECK(system(cmd) == 0);
  snprintf(shipped, sizeof shipped, "%s/models/%s.fmbmodal.yaml", FLEXMB_SOURCE_DIR, w->file);
  fmb_modal *a = load(out), *b = load(shipped);
  CHECK(a && b);
  if (a && b && a->n_nodes == b->n_nodes && a->n_modes == b->n_modes) {
    int s = a->n_modes, nn = a->n_nodes;
    double dpos = 0.0, dmass = 0.0;
    for (int k = 0; k < nn; k++) {
      for (int c = 0; c < 3; c++)
        dpos = fmax(dpos, fabs(a->node_pos[3 * k + c] - b->node_pos[3 * k + c]));
      dmass = fmax(dmass, fabs(a->node_mass[k] / b->node_mass[k] - 1.0));
    }
    CHECK(dpos <= 4 * DBL_EPSILON * w->length && dmass <= 4 * DBL_EPSILON);
    for (int i = 0; i < s; i++) {
      double big = 0.0, d = 0.0, dot = 0.0;
      for (size_t q = 0; q < 3 * (size_t)nn; q++)
        dot += a->phi[q * s + i] * b->phi[q * s + i];
      for (size_t q = 0; q < 3 * (size_t)nn; q++) {
        big = fmax(big, fabs(b->phi[q * s + i]));
        d = fmax(d, fabs((dot < 0 ? -1 : 1) * a->phi[q * s + i] - b->phi[q * s + i]));
      }
      double df = fabs(a->freq_hz[i] / b->freq_hz[i] - 1.0);
      printf("%-26s mode %2d regenerated: frequency %.1e (bound %.1e), shape %.1e (bound %.1e)\n",
             w->file, i + 1, df, FLOOR_MULT * ff[i], d / big, FLOOR_MULT * fs[i]);
      CHECK(dot > 0); /* the same sign convention */
      CHECK(df <= FLOOR_MULT * ff[i]);
      CHECK(d / big <= FLOOR_MULT * fs[i]);
      CHECK(a->zeta[i] == b->zeta[i]);
    }
    for (int q = 0; q < 3 * s; q++) /* root clamped: the hinge does not move */
      CHECK(a->phi_t[q] == 0.0 && b->phi_t[q] == 0.0 && a->phi_r[q] == 0.0 && b->phi_r[q] == 0.0);
  } else
    CHECK(0);
  fmb_modal_free(a);
  fmb_modal_free(b);
  remove(out);
}

int main(void) {
  for (size_t k = 0; k < sizeof wings / sizeof wings[0]; k++)
    RUN_CASE(regenerate(&wings[k]));
  TEST_MAIN_END();
}
