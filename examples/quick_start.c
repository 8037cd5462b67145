/* The README's example: load a model, set a joint's angle and rate, hold a torque on it in the
 * control buffer, take 2,000 Gill steps with the run's guards on. */
#include <flexmb/files.h>
#include <flexmb/flexmb.h>
#include <flexmb/run.h>
#include <stdio.h>

int main(int argc, char **argv) {
  fmb_error err;
  fmb_model *m = fmb_model_load(argc > 1 ? argv[1] : "models/post_impact_rigid.yaml", &err);
  fmb_data *d = m ? fmb_data_create(m, NULL, &err) : NULL; /* NULL: the default options */
  int th2 = m ? fmb_model_find_coord(m, "theta2") : -1;    /* a rate index, -1 if none */
  if (!d || th2 < 0) {
    char msg[2048];
    fprintf(stderr, "%s\n", d ? "no coordinate theta2" : fmb_error_format(&err, msg, sizeof msg));
    return 2;
  }
  double *s = fmb_data_state(d);         /* [positions nq; rates ny; work] */
  s[fmb_model_coord_qidx(m, th2)] = 0.5; /* theta2 = 0.5 rad (its position) */
  s[fmb_model_nq(m) + th2] = 0.1;        /* and 0.1 rad/s (its rate) */
  fmb_data_ctrl(d)[th2] = 0.5;           /* 0.5 N m on theta2, held over every step */
  fmb_data_set_health(d, NULL);          /* the CLI's step guard and health monitor */
  fmb_stepper *gill = fmb_stepper_create_with(FMB_METHOD_GILL, fmb_model_nstate(m), NULL, &err);
  fmb_outputs o;
  fmb_status st = gill ? FMB_OK : err.status; /* NULL: err says why */
  for (int k = 0; k < 2000 && st == FMB_OK; k++)
    st = fmb_step(m, d, gill, 0.01, &err); /* 20 s; err: what, where, when */
  if (st == FMB_OK)
    st = fmb_outputs_eval(m, d, &o, &err);
  char msg[2048];
  if (st == FMB_OK)
    printf("t = %g s, kinetic energy %.9f J, angular momentum [%.3g %.3g %.3g] N m s\n",
           fmb_data_time(d), o.energy_kinetic, o.angmom[0], o.angmom[1], o.angmom[2]);
  else
    fprintf(stderr, "%s\n", fmb_error_format(&err, msg, sizeof msg));
  fmb_stepper_free(gill);
  fmb_data_free(d);
  fmb_model_free(m);
  return st == FMB_OK ? 0 : (int)st;
}
