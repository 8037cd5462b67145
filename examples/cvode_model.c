/* CVODE on a model, without a scenario file, through the public API alone.
 *
 * Loads a shipped model (the post-impact robot and target with flexible wings), sets the
 * base spinning and two joints turning, and integrates the free motion (no torques, no
 * damping) with CVODE BDF for 10 s, printing the energy and the momenta every second. With
 * nothing acting on the system, all three stay at their initial values: the printed drift
 * is the integrator's error, of the order of rtol.
 *
 *   cvode_model [MODEL_FILE]         (default: models/post_impact_flex.yaml)
 */
#include <math.h>
#include <stdio.h>

#include <flexmb/files.h>

static int fail(const fmb_error *err) {
  char buf[2048];
  fprintf(stderr, "cvode_model: %s\n", fmb_error_format(err, buf, sizeof buf));
  return err->status;
}

static double norm3(const double v[3]) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "models/post_impact_flex.yaml";
  fmb_error err;
  fmb_model *m = fmb_model_load(path, &err);
  if (!m)
    return fail(&err);
  fmb_data *d = fmb_data_create(m, NULL, &err); /* default options; no inputs set */
  if (!d)
    return fail(&err);

  /* the initial state: zero pose and deflection; the rates ẏ follow the ny coordinates */
  double *state = fmb_data_state(d);
  int ny = fmb_model_ny(m);
  state[ny + fmb_model_find_coord(m, "gamma1")] = 0.05; /* base spin (rad/s) */
  state[ny + fmb_model_find_coord(m, "theta1")] = 0.2;  /* joint 1 (rad/s) */
  state[ny + fmb_model_find_coord(m, "theta4")] = -0.1; /* joint 4 (rad/s) */

  /* CVODE BDF to rtol 1e-10; t_stop: it never steps past the last output */
  fmb_stepper_options so;
  fmb_stepper_options_default(&so);
  so.rtol = 1e-10;
  so.atol = 1e-12;
  so.t_stop = 10.0;
  fmb_stepper *cvode =
      fmb_stepper_create_with(FMB_METHOD_CVODE_BDF, fmb_model_nstate(m), &so, &err);
  if (!cvode)
    return fail(&err);

  printf("# %s: free motion, %s, rtol %g\n", fmb_model_name(m),
         fmb_method_name(FMB_METHOD_CVODE_BDF), so.rtol);
  printf("# t (s)  theta1 (rad)  energy (J)  momentum x y z (kg m/s)  angular momentum x y z "
         "(kg m^2/s)\n");
  fmb_outputs o0, o;
  for (int k = 0; k <= 10; k++) {
    double t_out = 1.0 * k;
    if (k > 0 && fmb_advance(m, d, cvode, t_out, &err) != FMB_OK)
      return fail(&err);
    if (fmb_outputs_eval(m, d, &o, &err) != FMB_OK)
      return fail(&err);
    if (k == 0)
      o0 = o;
    printf("%5.1f %9.6f %.12f  %.12e %.12e %.12e  %.12e %.12e %.12e\n", fmb_data_time(d),
           state[fmb_model_find_coord(m, "theta1")], o.energy_kinetic + o.energy_elastic,
           o.momentum[0], o.momentum[1], o.momentum[2], o.angmom[0], o.angmom[1], o.angmom[2]);
  }
  double dp[3], dl[3];
  for (int i = 0; i < 3; i++)
    dp[i] = o.momentum[i] - o0.momentum[i], dl[i] = o.angmom[i] - o0.angmom[i];
  double e0 = o0.energy_kinetic + o0.energy_elastic, e = o.energy_kinetic + o.energy_elastic;
  printf("# drift at 10 s (relative): energy %.2e, momentum %.2e, angular momentum %.2e\n",
         fabs(e - e0) / e0, norm3(dp) / o0.momentum_scale, norm3(dl) / o0.angmom_scale);

  fmb_stepper_stats st;
  fmb_stepper_get_stats(cvode, &st);
  printf("# %ld steps, %ld right-hand sides, %ld Jacobians, last step %.3g s\n", st.steps,
         st.rhs_evals, st.jac_evals, st.last_step);
  fmb_stepper_free(cvode);
  fmb_data_free(d);
  fmb_model_free(m);
  return 0;
}
