/* The joints' limits in a run (src/run/joint_limits.c): V1's model with position limits and
 * efforts set in its spec (the model file's limits: keys give the same spec). The joint H5
 * (theta2) is driven by Table 4's constant 2 N m and turns past an upper limit put just above
 * its start: the run reports H5, the first sample beyond the limit and the extreme value, as
 * an independent step-by-step integration finds them, in the report and in the summary JSON;
 * an effort of 1.5 N m on H5 is exceeded from t = 0 (value 2), one of 20 N m on H4 (at most
 * 10 N m) is not; with wide limits the run reports nothing; with limits_stop the run stops
 * at the first sample beyond. A velocity limit in the spec is reported beside the position
 * limit, and refused when it is not a finite number >= 0 or on a free hinge. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/run.h"
#include "testmodels.h"
#include "testutil.h"

#define UPPER 1.62 /* theta2 starts at pi/2 = 1.5708 and turns up */

/* V1 with H5's limits [lower, upper] and the efforts of H5 and H4 (0: none). */
static fmb_scenario *v1_with_limits(double lower, double upper, double e5, double e4) {
  fmb_scenario *sc = tm_scenario("models/scenarios/V1.yaml");
  char path[1024];
  snprintf(path, sizeof path, "%s/models/pre_impact_rigid.yaml", FLEXMB_SOURCE_DIR);
  fmb_error err;
  fmb_model_spec *sp = fmb_model_spec_load(path, &err);
  CHECK(sc && sp);
  if (!sc || !sp)
    return NULL;
  for (int j = 0; j < sp->n_hinges; j++) {
    fmb_hinge_spec *h = &sp->hinges[j];
    if (!strcmp(h->name, "H5"))
      h->has_limits = 1, h->lower = lower, h->upper = upper, h->effort = e5;
    if (!strcmp(h->name, "H4"))
      h->effort = e4;
  }
  fmb_model *m = fmb_model_compile(sp, &err);
  fmb_model_spec_free(sp);
  CHECK(m != NULL && fmb_model_nstate(m) == fmb_model_nstate(sc->model));
  fmb_model_free(sc->model);
  sc->model = m;
  return sc;
}

/* The first sample at which theta2 > UPPER and its largest value, stepping V1 with Gill. */
static void expected(const fmb_scenario *sc, double tf, double *t_first, double *qmax) {
  const fmb_model *m = sc->model;
  fmb_data *d = fmb_data_create(m, &sc->options, NULL);
  fmb_data_set_input(d, fmb_scenario_inputs, (void *)sc);
  memcpy(fmb_data_state(d), sc->state0, sizeof(double) * (size_t)fmb_model_nstate(m));
  fmb_stepper *st = fmb_stepper_create(FMB_METHOD_GILL, fmb_model_nstate(m));
  int iq = fmb_model_find_coord(m, "theta2");
  fmb_error err;
  *t_first = NAN, *qmax = fmb_data_state(d)[iq];
  for (long k = 1; k <= lround(tf / sc->dt); k++) {
    CHECK(fmb_step(m, d, st, sc->dt, &err) == FMB_OK);
    double q = fmb_data_state(d)[iq];
    if (q > UPPER && isnan(*t_first))
      *t_first = (double)k * sc->dt;
    *qmax = fmax(*qmax, q);
  }
  fmb_stepper_free(st);
  fmb_data_free(d);
}

static fmb_status run(fmb_scenario *sc, double tf, int stop, const char *csv, fmb_run_report *rep,
                      fmb_error *err) {
  fmb_run_options ro;
  fmb_run_options_default(&ro);
  ro.t_final_set = 1, ro.t_final = tf;
  fmb_health_options_default(&ro.health);
  ro.health_set = 1, ro.health.limits_stop = stop;
  return fmb_run_scenario(sc, &ro, csv, rep, err);
}

/* The number after "key": in text from p, NAN if none. */
static double json_number(const char *p, const char *key) {
  char k[64];
  snprintf(k, sizeof k, "\"%s\": ", key);
  const char *q = p ? strstr(p, k) : NULL;
  return q ? strtod(q + strlen(k), NULL) : NAN;
}

static char *read_text(const char *path) {
  static char buf[1 << 16];
  FILE *fp = fopen(path, "r");
  size_t n = fp ? fread(buf, 1, sizeof buf - 1, fp) : 0;
  buf[n] = '\0';
  if (fp)
    fclose(fp);
  return buf;
}

static void test_beyond(void) {
  fmb_scenario *sc = v1_with_limits(-3.0, UPPER, 1.5, 20.0);
  if (!sc)
    return;
  double tf = 3.0, t_first, qmax;
  expected(sc, tf, &t_first, &qmax);
  CHECK(t_first > 0.05 && t_first < tf); /* it does leave, and not at once */
  fmb_run_report rep;
  fmb_error err;
  CHECK(run(sc, tf, 0, "limits.csv", &rep, &err) == FMB_OK);
  const fmb_health_report *h = &rep.health;
  fprintf(stderr,
          "H5 beyond %.3g: reported at t = %.6g s (expected %.6g), extreme %.9g (expected "
          "%.9g); effort events %d, warnings %d: %s\n",
          UPPER, h->joint_limits[0].first_time, t_first, h->joint_limits[0].value, qmax,
          h->n_effort_exceeded, h->warnings, h->first_warning);
  CHECK(h->n_joint_limits == 1 && !strcmp(h->joint_limits[0].joint, "H5"));
  CHECK(h->joint_limits[0].first_time == t_first);
  CHECK(fabs(h->joint_limits[0].value - qmax) <= 1e-12 * qmax); /* steps to k dt */
  CHECK(h->joint_limits[0].lower == -3.0 && h->joint_limits[0].upper == UPPER);
  /* the effort: H5's 2 N m beyond 1.5 from t = 0; H4's 10 sin within 20 */
  CHECK(h->n_effort_exceeded == 1 && !strcmp(h->effort_exceeded[0].joint, "H5"));
  CHECK(h->effort_exceeded[0].first_time == 0.0 && h->effort_exceeded[0].value == 2.0);
  CHECK(h->warnings >= 2 && strstr(h->first_warning, "H5"));
  /* the summary JSON */
  const char *js = read_text("limits.summary.json");
  const char *jl = strstr(js, "\"joint_limits\": [{\"joint\": \"H5\"");
  const char *je = strstr(js, "\"effort_exceeded\": [{\"joint\": \"H5\"");
  CHECK(jl && je);
  CHECK(fabs(json_number(jl, "first_time") - t_first) <= 1e-9 * t_first);
  CHECK(fabs(json_number(jl, "value") - qmax) <= 1e-9 * qmax);
  CHECK(json_number(jl, "upper") == UPPER && json_number(jl, "lower") == -3.0);
  CHECK(json_number(je, "value") == 2.0 && json_number(je, "effort") == 1.5);
  /* with limits_stop the run stops at the first sample beyond, naming the joint */
  CHECK(run(sc, tf, 1, NULL, &rep, &err) == FMB_ERR_NUMERIC);
  CHECK(!strcmp(err.where, "H5") || strstr(err.msg, "H5"));
  fmb_scenario_free(sc);
}

static void test_within(void) {
  fmb_scenario *sc = v1_with_limits(-10.0, 10.0, 2.0, 20.0); /* 2 N m is not beyond 2 */
  if (!sc)
    return;
  fmb_run_report rep;
  fmb_error err;
  CHECK(run(sc, 3.0, 1, "within.csv", &rep, &err) == FMB_OK);
  CHECK(rep.health.n_joint_limits == 0 && rep.health.n_effort_exceeded == 0);
  const char *js = read_text("within.summary.json");
  CHECK(strstr(js, "\"joint_limits\": [],") && strstr(js, "\"effort_exceeded\": [],"));
  fmb_scenario_free(sc);
}

/* V1's spec with H5's (or hinge name's) velocity limit v, compiled; NULL if refused. */
static fmb_model *v1_velocity(const char *name, double v, fmb_error *err) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/pre_impact_rigid.yaml", FLEXMB_SOURCE_DIR);
  fmb_model_spec *sp = fmb_model_spec_load(path, err);
  CHECK(sp != NULL);
  if (!sp)
    return NULL;
  for (int j = 0; j < sp->n_hinges; j++)
    if (!strcmp(sp->hinges[j].name, name)) {
      sp->hinges[j].velocity = v;
      if (!strcmp(name, "H5")) /* and a position limit: one entry of each kind */
        sp->hinges[j].has_limits = 1, sp->hinges[j].lower = -3, sp->hinges[j].upper = UPPER;
    }
  fmb_model *m = fmb_model_compile(sp, err);
  fmb_model_spec_free(sp);
  return m;
}

/* A velocity limit in the spec: kept (fmb_model_hinge_velocity), reported as a joint_limits
 * entry of kind velocity beside H5's position entry; NaN, negative or on a free hinge refused. */
static void test_velocity(void) {
  fmb_error err;
  fmb_model *m = v1_velocity("H5", 0.15, &err);
  CHECK(m != NULL);
  if (!m)
    return;
  int j5 = fmb_model_find_hinge(m, "H5");
  CHECK(fmb_model_hinge_velocity(m, j5) == 0.15 && fmb_model_hinge_velocity(m, 0) == 0.0);
  CHECK(isnan(fmb_model_hinge_velocity(m, -1)));
  fmb_scenario *sc = tm_scenario("models/scenarios/V1.yaml");
  CHECK(sc != NULL);
  if (!sc) {
    fmb_model_free(m);
    return;
  }
  fmb_model_free(sc->model);
  sc->model = m;
  fmb_run_report rep;
  CHECK(run(sc, 3.0, 0, "velocity.csv", &rep, &err) == FMB_OK);
  const fmb_health_report *h = &rep.health;
  int np = 0, nv = 0;
  for (int k = 0; k < h->n_joint_limits; k++) {
    const fmb_joint_event *e = &h->joint_limits[k];
    CHECK(!strcmp(e->joint, "H5"));
    np += e->kind == FMB_JOINT_POSITION;
    if (e->kind == FMB_JOINT_VELOCITY) {
      nv++;
      CHECK(e->lower == -0.15 && e->upper == 0.15 && fabs(e->value) > 0.15);
    }
  }
  CHECK(np == 1 && nv == 1 && h->n_joint_limits == 2);
  const char *js = read_text("velocity.summary.json");
  CHECK(strstr(js, "\"kind\": \"velocity\"}") && strstr(js, "\"kind\": \"position\"}"));
  fmb_scenario_free(sc);
  const char *bad[3] = {"H5", "H5", "H1"};
  double v[3] = {NAN, -1, 1};
  for (int k = 0; k < 3; k++) {
    m = v1_velocity(bad[k], v[k], &err);
    CHECK(m == NULL && strstr(err.msg, "velocity") != NULL);
    fmb_model_free(m);
  }
}

int main(void) {
  RUN_CASE(test_beyond());
  RUN_CASE(test_within());
  RUN_CASE(test_velocity());
  TEST_MAIN_END();
}
