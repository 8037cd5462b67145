/* The actuators of a model file and of a scenario (src/io/actuators_file.c) and what a run makes
 * of them (src/run/columns.c, run_actuators.c):
 *   - tests/data/actuators_base.yaml: four wheels added as rotor bodies on revolute hinges
 *     (inertia J a a^T + J_t (E - a a^T), the thin disc's J_t = J / 2 by default), a motor on
 *     H2; their columns by name (<name>_speed, _h, _torque), a near miss with its suggestion;
 *   - a scenario holding rw1 at 0.5 N m (clipped to 0.2) and m1 at 2 N m for 10 s: the CSV's
 *     rw1_torque column is 0.2 on every row, rw1_h = 0.2 t, and the summary lists each
 *     actuator with the peak momentum 0.2 t_final, the time torque-saturated 10 s from t = 0;
 *   - a model without actuators has none of these columns and no "actuators" key. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "flexmb/run.h"
#include "testutil.h"

static void test_model(void) {
  fmb_error err;
  fmb_model_spec *sp = fmb_model_spec_load(FLEXMB_TEST_DATA "/actuators_base.yaml", &err);
  CHECK(sp != NULL);
  if (!sp)
    return;
  CHECK(sp->n_bodies == 6 && sp->n_hinges == 6 && sp->n_actuators == 5);
  CHECK(!strcmp(sp->actuators[0].name, "m1") && sp->actuators[0].type == FMB_ACTUATOR_MOTOR);
  const fmb_body_spec *r1 = &sp->bodies[2]; /* rw1, axis (s, 0, c) */
  double s = 0.816496580927726, c = 0.577350269189626, J = 0.2, Jt = 0.1;
  CHECK(!strcmp(r1->name, "rw1") && r1->mass == 8);
  CHECK_NEAR(r1->inertia[0], Jt + (J - Jt) * s * s, 1e-15);
  CHECK_NEAR(r1->inertia[2], (J - Jt) * s * c, 1e-15);
  CHECK_NEAR(r1->inertia[4], Jt, 1e-15);
  CHECK(sp->hinges[2].type == FMB_HINGE_REVOLUTE && !strcmp(sp->hinges[2].parent, "B1"));
  CHECK(!strcmp(sp->hinges[2].coord[0], "rw1") && sp->hinges[2].p[0] == 0.4);
  fmb_model *m = fmb_model_compile(sp, &err);
  fmb_model_spec_free(sp);
  CHECK(m != NULL);
  if (!m)
    return;
  CHECK(fmb_model_nact(m) == 5 && fmb_model_find_actuator(m, "rw4") == 4);
  CHECK(fmb_model_actuator_body(m, 1) == fmb_model_find_body(m, "B1"));
  CHECK(fmb_model_actuator_hinge(m, 0) == fmb_model_find_hinge(m, "H2"));
  CHECK(fmb_model_actuator_type(m, 9) == FMB_ACTUATOR_WHEEL && !fmb_model_actuator_name(m, 9));
  fmb_data *d = fmb_data_create(m, NULL, NULL);
  int nq = fmb_model_nq(m);
  fmb_data_state(d)[nq + fmb_model_find_coord(m, "rw1")] = 30;
  fmb_data_act(d)[1] = 0.3;
  double v = 0;
  CHECK(fmb_column_value(m, d, "rw1_speed", &v, &err) == FMB_OK && v == 30);
  CHECK(fmb_column_value(m, d, "rw1_h", &v, &err) == FMB_OK);
  CHECK_NEAR(v, J * 30, 1e-14);
  CHECK(fmb_column_value(m, d, "rw1_torque", &v, &err) == FMB_OK && v == 0.2); /* clipped */
  CHECK(fmb_column_value(m, d, "m1_h", &v, &err) == FMB_ERR_INPUT); /* a motor has no _h */
  CHECK(fmb_column_value(m, d, "rw1_torqe", &v, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "did you mean 'rw1_torque'") != NULL);
  char names[256][FMB_NAME_MAX];
  int n = fmb_csv_columns(m, names, 256);
  CHECK(n <= 256 && !strcmp(names[n - 1], "rw4_torque") && !strcmp(names[n - 14], "m1_speed"));
  fmb_data_free(d);
  fmb_model_free(m);
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n)
    n = 0;
  if (b)
    b[n] = 0;
  fclose(f);
  return b;
}

static void test_run(void) {
  const char *scen = "actuators_run.yaml";
  FILE *f = fopen(scen, "w");
  CHECK(f != NULL);
  if (!f)
    return;
  fprintf(f,
          "format: flexmb-scenario\nversion: 1\nmodel: %s/actuators_base.yaml\nt_final: 10\n"
          "dt: 0.01\noutput_every: 100\nactuators:\n  rw1: 0.5\n  m1: 2\n",
          FLEXMB_TEST_DATA);
  fclose(f);
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load(scen, &err);
  CHECK(sc != NULL);
  if (!sc)
    return;
  CHECK(sc->act_command && sc->act_command[1] == 0.5 && sc->act_command[0] == 2);
  fmb_run_report rep;
  CHECK(fmb_run_scenario(sc, NULL, "actuators_run.csv", &rep, &err) == FMB_OK);
  fmb_scenario_free(sc);
  char *csv = slurp("actuators_run.csv"), *js = slurp("actuators_run.summary.json");
  CHECK(csv && js);
  if (csv && js) {
    /* the header's last columns, then each row's rw1_h and rw1_torque */
    CHECK(strstr(csv, ",m1_speed,m1_torque,rw1_speed,rw1_h,rw1_torque,rw2_speed,") != NULL);
    char *hdr_end = strchr(csv, '\n'), *p = hdr_end + 1;
    int cols = 1, col_h = -1;
    for (char *q = csv; q < hdr_end; q++)
      if (*q == ',') {
        cols++;
        if (!strncmp(q + 1, "rw1_h,", 6))
          col_h = cols - 1;
      }
    int rows = 0;
    while (*p && col_h >= 0) {
      double vals[256];
      int k = 0;
      char *e;
      for (; k < cols && k < 256; k++) {
        vals[k] = strtod(p, &e);
        p = e + 1;
      }
      CHECK_NEAR(vals[col_h], 0.2 * vals[0], 1e-12);
      CHECK(vals[col_h + 1] == 0.2);
      rows++;
    }
    CHECK(rows == 11);
    CHECK(strstr(js, "\"actuators\": [{\"name\": \"m1\"") != NULL);
    char *r1 = strstr(js, "{\"name\": \"rw1\"");
    CHECK(r1 != NULL);
    if (r1) {
      CHECK(strstr(r1, "\"peak_momentum_Nms\": 2,") != NULL);
      CHECK(strstr(r1, "\"torque_saturated_s\": 10,") != NULL);
      CHECK(strstr(r1, "\"first_saturation_s\": 0}") != NULL);
    }
    char *r2 = strstr(js, "{\"name\": \"rw2\"");
    CHECK(r2 && strstr(r2, "\"first_saturation_s\": null}") != NULL);
  }
  free(csv);
  free(js);

  /* no actuators: no columns, no key */
  f = fopen("plain_run.yaml", "w");
  fprintf(f,
          "format: flexmb-scenario\nversion: 1\nmodel: %s/../../models/pre_impact_rigid.yaml\n"
          "t_final: 0.1\ndt: 0.01\n",
          FLEXMB_TEST_DATA);
  fclose(f);
  if ((sc = fmb_scenario_load("plain_run.yaml", &err))) {
    CHECK(!sc->act_command);
    CHECK(fmb_run_scenario(sc, NULL, "plain_run.csv", &rep, &err) == FMB_OK);
    fmb_scenario_free(sc);
    js = slurp("plain_run.summary.json");
    CHECK(js && !strstr(js, "actuators"));
    free(js);
  } else {
    CHECK(0);
  }
}

/* A thruster's summary: 10 N at duty 0.3 of a 1 s period for 5 s: 5 pulses, 15 N s, and
 * 15 / (220 g0) kg of propellant; its column <name>_force. */
static void test_thruster_run(void) {
  FILE *f = fopen("thruster_model.yaml", "w");
  CHECK(f != NULL);
  if (!f)
    return;
  fprintf(f, "format: flexmb-model\nversion: 1\nbodies:\n  - {name: B1, mass: 500, inertia: [100, "
             "120, 150]}\nhinges:\n  - {name: H1, type: free, parent: B0, child: B1}\n"
             "actuators:\n  thrusters:\n    - {name: t1, body: B1, pos: [0, 1, 0], direction: [1, "
             "0, 0], force: 10, pwm_period: 1, min_impulse: 0.5, isp: 220}\n");
  fclose(f);
  f = fopen("thruster_run.yaml", "w");
  fprintf(f, "format: flexmb-scenario\nversion: 1\nmodel: thruster_model.yaml\nt_final: 5\n"
             "dt: 0.01\noutput_every: 10\nactuators:\n  t1: 0.3\n");
  fclose(f);
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load("thruster_run.yaml", &err);
  CHECK(sc != NULL);
  if (!sc)
    return;
  fmb_run_report rep;
  CHECK(fmb_run_scenario(sc, NULL, "thruster_run.csv", &rep, &err) == FMB_OK);
  fmb_scenario_free(sc);
  char *js = slurp("thruster_run.summary.json"), *csv = slurp("thruster_run.csv");
  CHECK(js && csv);
  if (js && csv) {
    char *t1 = strstr(js, "{\"name\": \"t1\"");
    CHECK(t1 != NULL);
    double impulse = t1 ? strtod(strstr(t1, "\"impulse_Ns\": ") + 14, NULL) : 0;
    double prop = t1 ? strtod(strstr(t1, "\"propellant_kg\": ") + 17, NULL) : 0;
    CHECK_NEAR(impulse, 15, 1e-9);
    CHECK_NEAR(prop, 15 / (220 * 9.80665), 1e-9);
    CHECK(t1 && strstr(t1, "\"pulses\": 5,") != NULL);
    CHECK(strstr(csv, ",t1_force\n") != NULL);
  }
  free(js);
  free(csv);
}

int main(void) {
  RUN_CASE(test_model());
  RUN_CASE(test_run());
  RUN_CASE(test_thruster_run());
  TEST_MAIN_END();
}
