/* Prescribed coordinates (src/engine/forward.c): the reduced solve reproduces the free solution
 * when the prescribed accelerations are those of the free motion (with lambda = 0), the constraint
 * force equals the torque that produces the motion when the input is removed, and locked
 * joints hold with lambda = -tau. */
#include <math.h>
#include <string.h>

#include "testmodels.h"
#include "testutil.h"

typedef struct {
  double *tau;
  int ny;
} tin;
static int inputs(double t, const double *s, double *tau, double *w, void *u) {
  (void)t, (void)s, (void)w;
  tin *ti = u;
  memcpy(tau, ti->tau, sizeof(double) * (size_t)ti->ny);
  return 0;
}
typedef struct {
  const double *ydd;
  int ny;
} pin;
static int prescribe(double t, const double *s, double *ydd, void *u) {
  (void)t, (void)s;
  pin *p = u;
  memcpy(ydd, p->ydd, sizeof(double) * (size_t)p->ny);
  return 0;
}

int main(void) {
  fmb_model *m = tm_load("models/post_impact_rigid.yaml");
  CHECK(m != NULL);
  if (!m)
    TEST_MAIN_END();
  int ny = fmb_model_ny(m), ns = fmb_model_nstate(m);
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  double *s = calloc((size_t)ns, 8), *ds = calloc((size_t)ns, 8), *ds2 = calloc((size_t)ns, 8);
  double *tau = calloc((size_t)ny, 8), *yddf = calloc((size_t)ny, 8);
  tin ti = {tau, ny};
  pin pi = {yddf, ny};
  fmb_error err;
  int joints[7];
  for (int k = 0; k < 7; k++) {
    char nm[16];
    snprintf(nm, sizeof nm, "theta%d", k + 1);
    joints[k] = fmb_model_find_coord(m, nm);
  }
  for (int tr = 0; tr < 5; tr++) {
    tm_random_state(m, s, 1.0, 0.5);
    memset(tau, 0, sizeof(double) * (size_t)ny);
    for (int k = 0; k < 7; k++)
      tau[joints[k]] = 3 * tm_rand();
    fmb_data_set_input(d, inputs, &ti);
    for (int k = 0; k < 7; k++)
      fmb_data_set_prescribed(d, joints[k], 0);
    CHECK(fmb_forward(m, d, 0, s, ds, &err) == FMB_OK);
    memcpy(yddf, ds + ny, sizeof(double) * (size_t)ny);
    /* prescribe the free accelerations of the joints, same input: same motion, lambda 0 */
    for (int k = 0; k < 7; k++)
      fmb_data_set_prescribed(d, joints[k], 1);
    fmb_data_set_prescribe_fn(d, prescribe, &pi);
    CHECK(fmb_forward(m, d, 0, s, ds2, &err) == FMB_OK);
    double e = 0, l = 0;
    for (int i = 0; i < ny; i++) {
      e = fmax(e, fabs(ds2[ny + i] - ds[ny + i]) / (1 + fabs(ds[ny + i])));
      l = fmax(l, fabs(fmb_data_constraint_forces(d)[i]));
    }
    CHECK(e < 1e-10);
    CHECK(l < 1e-9);
    /* no input: lambda is the torque that realizes the motion */
    double *tsave = calloc((size_t)ny, 8);
    memcpy(tsave, tau, sizeof(double) * (size_t)ny);
    memset(tau, 0, sizeof(double) * (size_t)ny);
    CHECK(fmb_forward(m, d, 0, s, ds2, &err) == FMB_OK);
    double et = 0;
    for (int k = 0; k < 7; k++)
      et = fmax(et, fabs(fmb_data_constraint_forces(d)[joints[k]] - tsave[joints[k]]));
    for (int i = 0; i < ny; i++)
      e = fmax(e, fabs(ds2[ny + i] - ds[ny + i]) / (1 + fabs(ds[ny + i])));
    CHECK(et < 1e-9);
    CHECK(e < 1e-10);
    memcpy(tau, tsave, sizeof(double) * (size_t)ny);
    free(tsave);
    fmb_data_set_prescribe_fn(d, NULL, NULL);
  }
  /* locked joints at rest: nothing moves, lambda = -tau */
  memset(s, 0, sizeof(double) * (size_t)ns);
  CHECK(fmb_forward(m, d, 0, s, ds, &err) == FMB_OK);
  double acc = 0, lt = 0;
  for (int i = 0; i < ny; i++)
    acc = fmax(acc, fabs(ds[ny + i]));
  for (int k = 0; k < 7; k++)
    lt = fmax(lt, fabs(fmb_data_constraint_forces(d)[joints[k]] + tau[joints[k]]));
  CHECK(acc < 1e-12);
  CHECK(lt < 1e-12);
  CHECK(fmb_data_set_prescribed(d, ny, 1) == FMB_ERR_INPUT);
  CHECK(fmb_data_set_prescribed(d, -1, 1) == FMB_ERR_INPUT);
  free(s), free(ds), free(ds2), free(tau), free(yddf);
  fmb_data_free(d);
  fmb_model_free(m);
  TEST_MAIN_END();
}
