/* A capture scenario beyond its reading (capture_file.c parses): the geometry the reader
 * derives from what it parsed (the target's initial state from its grasp frame's start in the
 * gripper frame, the frame of a shape given by its axis, how far 9 numbers are from a
 * rotation), its accessors and its release. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "capture/capture_internal.h"
#include "io/load_options.h"
#include "util/vec3.h"

void fmbi_rotation_defect(const double R[9], double *worst, double *det) {
  *worst = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double g = R[3 * i] * R[3 * j] + R[3 * i + 1] * R[3 * j + 1] + R[3 * i + 2] * R[3 * j + 2];
      *worst = fmax(*worst, fabs(g - (i == j ? 1.0 : 0.0)));
    }
  *det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
         R[2] * (R[3] * R[7] - R[4] * R[6]);
}

void fmbi_frame_z(const double u[3], double R[9]) {
  double z[3], x[3], yv[3], t[3] = {1, 0, 0};
  v3_copy(z, u);
  if (fabs(z[0]) > 0.8)
    v3_set(t, 0, 1, 0);
  v3_cross(x, t, z);
  v3_scale(x, x, 1.0 / sqrt(v3_dot(x, x)));
  v3_cross(yv, z, x);
  for (int i = 0; i < 3; i++) {
    R[3 * i] = x[i];
    R[3 * i + 1] = yv[i];
    R[3 * i + 2] = z[i];
  }
}

int fmbi_capture_clear_pairs(fmb_capture_scenario *sc, const char *ma, const char *mb) {
  for (int i = 0; i < sc->n_shapes; i++)
    for (int j = 0; j < sc->n_shapes; j++)
      if (ma[i] && mb[j] && i != j) {
        if (sc->n_clear == CAP_MAX_CLEAR)
          return -1;
        sc->clear[sc->n_clear][0] = i;
        sc->clear[sc->n_clear][1] = j;
        sc->n_clear++;
      }
  return 0;
}

fmb_status fmbi_capture_target_start(fmb_capture_scenario *sc, int tb, const double off[3],
                                     const double euler_deg[3], const double vel[3],
                                     const double w_deg[3], fmb_error *err) {
  const double deg = 3.14159265358979323846 / 180;
  const fmb_model *m = sc->model;
  fmb_data *d = fmb_data_create(m, &sc->options, err);
  if (!d)
    return err->status;
  memcpy(fmb_data_state(d), sc->state0, sizeof(double) * (size_t)fmb_model_nstate(m));
  fmb_outputs o;
  fmb_status st = fmb_outputs_eval(m, d, &o, err);
  if (!st) {
    double rb[3], Ab[9], rG[3], AG[9], rN[3], AN[9], AT[9], rT[3], Re[9], tmp[3], eul[3], w[3];
    fmb_data_body_pose(d, fmb_model_find_body(m, sc->gripper_body), rb, Ab);
    m3_mul(AG, Ab, sc->grip_R);
    m3_mulv(tmp, Ab, sc->grip_pos);
    v3_add(rG, rb, tmp);
    m3_mulv(tmp, AG, off);
    v3_add(rN, rG, tmp);
    for (int k = 0; k < 3; k++) {
      eul[k] = euler_deg[k] * deg;
      w[k] = w_deg[k] * deg;
    }
    fmb_euler_xyz_to_matrix(eul, Re);
    m3_mul(AN, AG, Re);
    m3_mul_bt(AT, AN, sc->grasp_R);
    m3_mulv(tmp, AT, sc->grasp_pos);
    v3_sub(rT, rN, tmp);
    double vT[3], wT[3];
    m3_mulv(vT, AN, vel); /* velocity in the grasp frame's axes at t = 0 */
    m3_mulv(wT, AT, w);   /* angular velocity in the target frame */
    fmb_state_set_free_hinge(m, sc->state0, tb, rT, AT, vT, wT, NULL);
  }
  fmb_data_free(d);
  return st;
}

const fmb_model *fmb_capture_scenario_model(const fmb_capture_scenario *sc) {
  return sc->model;
}

int fmb_capture_scenario_warnings(const fmb_capture_scenario *sc, const fmb_error **warnings) {
  *warnings = sc->warnings;
  return sc->n_warnings;
}

void fmb_capture_scenario_free(fmb_capture_scenario *sc) {
  if (!sc)
    return;
  fmb_model_free(sc->model);
  fmb_model_spec_free(sc->spec);
  free(sc->state0);
  free(sc->warnings);
  fmbi_load_options_release(&sc->load);
  free(sc);
}
