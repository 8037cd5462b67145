/* The capture switch (src/capture/capture.c): the impulsive map from the pre-impact scene (robot
 * and free target) to the compounded system conserves total linear and angular momentum to 1e-10
 * relative, never increases kinetic energy, keeps every body's pose, and is the identity on
 * pre-impact motions that already satisfy the weld. The capture scenario
 * (src/capture/capture_run.c) runs through the switch with the same figures in its CSV. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/capture.h"
#include "testerror.h"
#include "testmodels.h"
#include "testutil.h"

static const double deg = 3.14159265358979323846 / 180.0;

static void m3mul(double *R, const double *A, const double *B) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      R[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* Pre-impact state: robot at eq. 124's Theta0 plus noise, random rates; the target placed with
 * its nozzle (C'10 - 1.8 x') near the end effector, random rates. */
static void pre_state(const fmb_model *pre, fmb_data *d, double vs) {
  double *s = fmb_data_state(d);
  tm_random_state(pre, s, 0.05, vs);
  static const char *joints[7] = {"theta1", "theta2", "theta3", "theta4",
                                  "theta5", "theta6", "theta7"};
  static const double th0[7] = {60, 90, 0, -60, 0, -30, 110};
  for (int k = 0; k < 7; k++)
    s[fmb_model_find_coord(pre, joints[k])] += th0[k] * deg;
  fmb_outputs o;
  fmb_error err;
  CHECK(fmb_outputs_eval(pre, d, &o, &err) == FMB_OK);
  double r10[3], A10[9], P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0}, At[9], rt[3];
  fmb_data_body_pose(d, fmb_model_find_body(pre, "B10"), r10, A10);
  double tilt[3] = {0.02, -0.03, 0.01}, Rt[9], AP[9];
  fmb_euler_xyz_to_matrix(tilt, Rt);
  m3mul(AP, A10, P1);
  m3mul(At, AP, Rt);
  double off[3] = {1.8 + 0.01, 0.02, -0.01}; /* C'10 from E, target frame, slightly off */
  for (int i = 0; i < 3; i++) {
    rt[i] = o.ee_pos[i];
    for (int k = 0; k < 3; k++)
      rt[i] += At[3 * i + k] * off[k];
  }
  double q[6], qd[6], v0[3] = {0, 0, 0};
  fmb_frame_to_free_hinge_coords(rt, At, v0, v0, NULL, q, qd);
  int it = fmb_model_find_coord(pre, "xt");
  for (int k = 0; k < 6; k++)
    s[it + k] = q[k];
}

static void conservation(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/capture_scene.yaml", FLEXMB_SOURCE_DIR);
  fmb_error err;
  fmb_model_spec *spec = fmb_model_spec_load(path, &err);
  CHECK(spec != NULL);
  if (!spec)
    return;
  fmb_model *pre = fmb_model_compile(spec, &err);
  CHECK(pre != NULL);
  CHECK(fmb_model_ny(pre) == 6 + 8 + 7 + 6 + 8);
  fmb_data *dpre = fmb_data_create(pre, NULL, &err);
  double grip[3] = {0, 0, 0.44};
  double worst_p = 0, worst_l = 0, worst_pos = 0, min_lost = INFINITY;
  for (int trial = 0; trial < 5; trial++) {
    pre_state(pre, dpre, 0.2);
    fmb_outputs o;
    CHECK(fmb_outputs_eval(pre, dpre, &o, &err) == FMB_OK);
    fmb_model_spec *ps = fmb_capture_weld_spec(spec, pre, dpre, "B10p", "B10", grip, &err);
    CHECK(ps != NULL);
    fmb_model *post = ps ? fmb_model_compile(ps, &err) : NULL;
    CHECK(post != NULL);
    if (!post) {
      char b[2048];
      fprintf(stderr, "%s\n", fmb_error_format(&err, b, sizeof b));
      fmb_model_spec_free(ps);
      continue;
    }
    CHECK(fmb_model_ny(post) == 29);
    fmb_data *dpost = fmb_data_create(post, NULL, &err);
    fmb_capture_report rep;
    fmb_status st = fmb_capture_map_state(pre, dpre, post, dpost, "B10p", "B10", &rep, &err);
    CHECK(st == FMB_OK);
    if (st != FMB_OK) {
      char b[2048];
      fprintf(stderr, "%s\n", fmb_error_format(&err, b, sizeof b));
    }
    CHECK(rep.momentum_error < 1e-10);
    CHECK(rep.angmom_error < 1e-10);
    CHECK(rep.position_error < 1e-12);
    CHECK(rep.energy_lost >= 0);
    CHECK(rep.energy_lost > 1e-3 * rep.energy_pre); /* random rates: a real impact */
    worst_p = fmax(worst_p, rep.momentum_error);
    worst_l = fmax(worst_l, rep.angmom_error);
    worst_pos = fmax(worst_pos, rep.position_error);
    min_lost = fmin(min_lost, rep.energy_lost / rep.energy_pre);
    /* impulse on the target = minus the momentum change of the robot */
    double p_t = 0;
    for (int k = 0; k < 3; k++)
      p_t += rep.impulse[k] * rep.impulse[k];
    CHECK(p_t > 0);

    /* identity on consistent motions: give the target the composite's rigid motion */
    {
      double *s = fmb_data_state(dpre);
      const double *sp = fmb_data_state_const(dpost);
      int nyp = fmb_model_ny(pre), nyq = fmb_model_ny(post);
      for (int i = 0; i < nyq; i++)
        s[nyp + fmb_model_find_coord(pre, fmb_model_coord_name(post, i))] = sp[nyq + i];
      fmb_outputs oq;
      CHECK(fmb_outputs_eval(post, dpost, &oq, &err) == FMB_OK);
      double rc[3], Ac[9], rt[3], At[9], v[3], w[3];
      fmb_data_body_pose(dpost, fmb_model_find_body(post, "B10"), rc, Ac);
      fmb_data_body_pose(dpre, fmb_model_find_body(pre, "B10p"), rt, At);
      fmb_data_point_velocity(post, dpost, fmb_model_find_body(post, "B10"), rt, v);
      double o0[3] = {0, 0, 0}, vo[3];
      fmb_data_point_velocity(post, dpost, fmb_model_find_body(post, "B10"), rc, vo);
      /* angular velocity: difference of point velocities over unit offsets */
      double px[3] = {rc[0] + 1, rc[1], rc[2]}, py[3] = {rc[0], rc[1] + 1, rc[2]}, vx[3], vy[3];
      fmb_data_point_velocity(post, dpost, fmb_model_find_body(post, "B10"), px, vx);
      fmb_data_point_velocity(post, dpost, fmb_model_find_body(post, "B10"), py, vy);
      /* v(p) - v(o) = w x e: e_x -> (0, w_z, -w_y), e_y -> (-w_z, 0, w_x) */
      w[0] = vy[2] - vo[2];
      w[1] = -(vx[2] - vo[2]);
      w[2] = vx[1] - vo[1];
      (void)o0;
      double q[6], qd[6];
      int it = fmb_model_find_coord(pre, "xt");
      fmb_frame_to_free_hinge_coords(rt, At, v, w, s + it + 3, q, qd);
      for (int k = 0; k < 6; k++)
        s[nyp + it + k] = qd[k];
      fmb_data *d2 = fmb_data_create(post, NULL, &err);
      fmb_capture_report r2;
      CHECK(fmb_capture_map_state(pre, dpre, post, d2, "B10p", "B10", &r2, &err) == FMB_OK);
      double dv = 0, vmax = 0;
      const double *s2 = fmb_data_state_const(d2);
      for (int i = 0; i < nyq; i++) {
        dv = fmax(dv, fabs(s2[nyq + i] - sp[nyq + i]));
        vmax = fmax(vmax, fabs(sp[nyq + i]));
      }
      CHECK(dv < 1e-9 * vmax);
      CHECK(fabs(r2.energy_lost) < 1e-10 * r2.energy_pre);
      if (trial == 0)
        printf("consistent motion: max |dv| = %.3g (of %.3g), energy lost %.3g J of %.3g J\n", dv,
               vmax, r2.energy_lost, r2.energy_pre);
      fmb_data_free(d2);
    }
    fmb_data_free(dpost);
    fmb_model_free(post);
    fmb_model_spec_free(ps);
  }
  printf("switch: momentum error %.3g, angular momentum error %.3g (relative), pose error %.3g m, "
         "energy lost >= %.3g of E_kin\n",
         worst_p, worst_l, worst_pos, min_lost);
  fmb_data_free(dpre);
  fmb_model_free(pre);
  fmb_model_spec_free(spec);
}

/* The shipped capture scenario, cut at 6 s: approach, contact, capture, then the compounded
 * system; the CSV's momentum columns are continuous across the two rows at the capture time
 * and kinetic energy drops there by the reported loss. */
static void scenario(void) {
  char path[1024], out[1100];
  snprintf(path, sizeof path, "%s/models/scenarios/capture.yaml", FLEXMB_SOURCE_DIR);
  snprintf(out, sizeof out, "test_capture_out.csv");
  fmb_error err;
  fmb_capture_scenario *sc = fmb_capture_scenario_load(path, &err);
  CHECK(sc != NULL);
  if (!sc) {
    char b[2048];
    fprintf(stderr, "%s\n", fmb_error_format(&err, b, sizeof b));
    return;
  }
  fmb_run_options ro;
  fmb_run_options_default(&ro);
  ro.t_final_set = 1, ro.t_final = 6.0;
  static fmb_capture_run_report rep;
  CHECK(fmb_capture_run(sc, &ro, out, &rep, &err) == FMB_OK);
  CHECK(rep.contact && rep.captured);
  CHECK(rep.t_contact > 0 && rep.t_contact < rep.t_capture);
  CHECK(rep.capture.momentum_error < 1e-10 && rep.capture.angmom_error < 1e-10);
  CHECK(rep.capture.energy_lost >= 0);
  CHECK(rep.clearance_min > 0);
  /* read back the two rows at the capture time */
  FILE *fp = fopen(out, "r");
  CHECK(fp != NULL);
  if (!fp) {
    fmb_capture_scenario_free(sc);
    return;
  }
  static char line[65536];
  char *names[1024];
  int nc = 0, iph = -1, ip = -1, il = -1, iek = -1;
  if (fgets(line, sizeof line, fp)) {
    for (char *tok = strtok(line, ",\n"); tok && nc < 1024; tok = strtok(NULL, ",\n"))
      names[nc++] = tok;
    for (int k = 0; k < nc; k++) {
      iph = strcmp(names[k], "phase") ? iph : k;
      ip = strcmp(names[k], "momentum_x") ? ip : k;
      il = strcmp(names[k], "angmom_x") ? il : k;
      iek = strcmp(names[k], "energy_kinetic") ? iek : k;
    }
  }
  CHECK(iph >= 0 && ip >= 0 && il >= 0 && iek >= 0);
  static double prev[1024], cur[1024];
  int found = 0;
  while (fgets(line, sizeof line, fp) && !found) {
    int k = 0;
    for (char *tok = strtok(line, ",\n"); tok && k < 1024; tok = strtok(NULL, ",\n"))
      cur[k++] = strtod(tok, NULL);
    if (iph >= 0 && cur[iph] == 2 && prev[iph] != 2 && prev[0] > 0) {
      found = 1;
      double pn = 0, dp = 0, ln = 0, dl = 0;
      for (int c = 0; c < 3; c++) {
        pn += prev[ip + c] * prev[ip + c], dp += pow(cur[ip + c] - prev[ip + c], 2);
        ln += prev[il + c] * prev[il + c], dl += pow(cur[il + c] - prev[il + c], 2);
      }
      CHECK(cur[0] == prev[0]); /* same time */
      CHECK(sqrt(dp / pn) < 1e-10);
      CHECK(sqrt(dl / ln) < 1e-10);
      CHECK(cur[iek] <= prev[iek]);
      CHECK_NEAR(prev[iek] - cur[iek], rep.capture.energy_lost, 1e-12 * prev[iek]);
      printf("capture CSV at t = %.6g s: |dp|/|p| = %.3g, |dL|/|L| = %.3g, energy lost %.6g J "
             "of %.6g J\n",
             cur[0], sqrt(dp / pn), sqrt(dl / ln), prev[iek] - cur[iek], prev[iek]);
    }
    memcpy(prev, cur, sizeof cur);
  }
  CHECK(found);
  fclose(fp);
  remove(out);
  fmb_capture_scenario_free(sc);
}

/* The weld spec shares the scene's modal data (one more reference each) and is freed by
 * fmb_model_spec_free in any order with the scene's spec. */
static void weld_spec_ownership(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/capture_scene.yaml", FLEXMB_SOURCE_DIR);
  fmb_error err;
  fmb_model_spec *spec = fmb_model_spec_load(path, &err);
  fmb_model *pre = spec ? fmb_model_compile(spec, &err) : NULL;
  fmb_data *dpre = pre ? fmb_data_create(pre, NULL, &err) : NULL;
  CHECK(spec && pre && dpre);
  if (!dpre)
    return;
  pre_state(pre, dpre, 0.2);
  fmb_outputs o;
  CHECK(fmb_outputs_eval(pre, dpre, &o, &err) == FMB_OK);
  double grip[3] = {0, 0, 0.44};
  fmb_model_spec *ps = fmb_capture_weld_spec(spec, pre, dpre, "B10p", "B10", grip, &err);
  CHECK(ps != NULL && ps->bodies != spec->bodies);
  int flexible = 0;
  for (int k = 0; ps && k < ps->n_bodies; k++)
    if (spec->bodies[k].modal) {
      flexible++;
      CHECK(ps->bodies[k].modal == spec->bodies[k].modal && ps->bodies[k].modal->refs == 2);
    }
  CHECK(flexible == 4);
  fmb_model_spec_free(spec); /* the scene first: the weld spec keeps its data */
  for (int k = 0; ps && k < ps->n_bodies; k++)
    if (ps->bodies[k].modal)
      CHECK(ps->bodies[k].modal->refs == 1);
  fmb_model *post = ps ? fmb_model_compile(ps, &err) : NULL;
  CHECK(post != NULL && fmb_model_ny(post) == 29);
  fmb_model_free(post);
  fmb_model_spec_free(ps);
  fmb_data_free(dpre);
  fmb_model_free(pre);
}

/* ---- shapes from the model ----------------------------------------------------------------- */

#define CAPTURE_DATA FLEXMB_TEST_DATA "/capture/"

/* The whole file at path (malloc'd, NUL-terminated; NULL if unreadable), its size in *n. */
static char *slurp(const char *path, long *n) {
  FILE *fp = fopen(path, "rb");
  char *buf = NULL;
  if (fp && fseek(fp, 0, SEEK_END) == 0 && (*n = ftell(fp)) >= 0 && fseek(fp, 0, SEEK_SET) == 0 &&
      (buf = malloc((size_t)*n + 1)) && fread(buf, 1, (size_t)*n, fp) == (size_t)*n)
    buf[*n] = '\0';
  else
    free(buf), buf = NULL;
  if (fp)
    fclose(fp);
  return buf;
}

static int run_capture(const char *scenario, const char *csv, fmb_capture_run_report *rep) {
  fmb_error err;
  fmb_capture_scenario *sc = fmb_capture_scenario_load(scenario, &err);
  CHECK(sc != NULL);
  if (!sc) {
    char buf[2048];
    fprintf(stderr, "  %s\n", fmb_error_format(&err, buf, sizeof buf));
    return -1;
  }
  fmb_run_options o;
  fmb_run_options_default(&o);
  fmb_status st = fmb_capture_run(sc, &o, csv, rep, &err);
  CHECK(st == FMB_OK);
  fmb_capture_scenario_free(sc);
  return st == FMB_OK ? 0 : -1;
}

/* The URDF gripper's collision shapes taken from the model (a box, a rolled cylinder, and the
 * sphere of a link welded into the palm) make the capture the shapes written out by hand
 * make: the same CSV, byte for byte, through contact (with friction) and capture. */
static void shapes_from_model(void) {
  fmb_capture_run_report a, b;
  if (run_capture(CAPTURE_DATA "from_model.yaml", "capture_from_model.csv", &a) ||
      run_capture(CAPTURE_DATA "explicit.yaml", "capture_explicit.csv", &b))
    return;
  CHECK(a.contact && a.max_force > 1 && a.captured && a.t_contact < a.t_capture);
  CHECK(a.max_force == b.max_force && a.t_capture == b.t_capture);
  long na = 0, nb = 0;
  char *ta = slurp("capture_from_model.csv", &na), *tb = slurp("capture_explicit.csv", &nb);
  CHECK(ta && tb && na == nb && na > 1000 && memcmp(ta, tb, (size_t)na) == 0);
  printf("shapes from the model: contact at %.4g s, largest force %.4g N, capture at %.4g s; "
         "CSVs of %ld bytes identical: %s\n",
         a.t_contact, a.max_force, a.t_capture, na,
         ta && tb && na == nb && !memcmp(ta, tb, (size_t)na) ? "yes" : "no");
  free(ta), free(tb);
  remove("capture_from_model.csv"), remove("capture_explicit.csv");
}

/* from_model.yaml with its geometry[0] entry replaced by entry (its model named by its full
 * path), written here. */
static void model_shape_fails(const char *entry, int line, const char *words) {
  long n = 0;
  char *t = slurp(CAPTURE_DATA "from_model.yaml", &n), path[] = "capture_bad_entry.yaml";
  const char *old = "  - {name: grip, body: palm, from_model: true}", *model = "model: scene.yaml";
  char *at = t ? strstr(t, old) : NULL, *mo = t ? strstr(t, model) : NULL;
  CHECK(at != NULL && mo != NULL && mo < at);
  if (!at || !mo || mo > at) {
    free(t);
    return;
  }
  FILE *fp = fopen(path, "w");
  CHECK(fp != NULL);
  if (fp) {
    fprintf(fp, "%.*smodel: %sscene.yaml%.*s%s%s", (int)(mo - t), t, CAPTURE_DATA,
            (int)(at - mo - strlen(model)), mo + strlen(model), entry, at + strlen(old));
    fclose(fp);
  }
  free(t);
  fmb_error err;
  fmb_capture_scenario *sc = fmb_capture_scenario_load(path, &err);
  CHECK(sc == NULL);
  fmb_capture_scenario_free(sc);
  if (!sc)
    check_error(&err, FMB_ERR_INPUT, "capture_bad_entry.yaml", line, words);
  remove(path);
}

/* What a shape taken from the model refuses, each at the entry's line: a mesh (naming the
 * URDF's line), a body without collision geometry, an unknown body, from_model false, a key
 * of a written shape, a name taken twice. */
static void model_shape_errors(void) {
  fmb_error err;
  fmb_capture_scenario *sc = fmb_capture_scenario_load(CAPTURE_DATA "mesh.yaml", &err);
  CHECK(sc == NULL);
  fmb_capture_scenario_free(sc);
  if (!sc) {
    check_error(&err, FMB_ERR_INPUT, "mesh.yaml", 6, "gripper_mesh.urdf:11 is a mesh");
    CHECK(strstr(err.msg, "package://gripper/meshes/palm.stl") != NULL);
  }
  model_shape_fails("  - {name: grip, body: base, from_model: true}", 8,
                    "body base has no collision geometry");
  model_shape_fails("  - {name: grip, body: plam, from_model: true}", 8, "did you mean 'palm'");
  model_shape_fails("  - {name: grip, body: palm, from_model: false}", 8,
                    "from_model must be true");
  model_shape_fails("  - {name: grip, body: palm, from_model: true, radius: 1}", 8, "radius");
  model_shape_fails("  - {name: grip, body: palm, from_model: true}\n"
                    "  - {name: grip_1, body: target, shape: sphere, radius: 0.1}",
                    9, "shape name 'grip_1' is used twice");
}

int main(void) {
  RUN_CASE(weld_spec_ownership());
  RUN_CASE(conservation());
  RUN_CASE(scenario());
  RUN_CASE(shapes_from_model());
  RUN_CASE(model_shape_errors());
  TEST_MAIN_END();
}
