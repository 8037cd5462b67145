/*
 * Internal helpers shared by the run drivers (simulate.c, capture_run.c, mission.c), the
 * integrators (integrators.c, sundials_integrators.c) and the CSV readers: wall-clock timing,
 * error records from a ready message, the Euler-angle guard, the output columns every run
 * writes, and CSV fields.
 */
#ifndef FLEXMB_RUN_COMMON_H
#define FLEXMB_RUN_COMMON_H

#include <stddef.h>
#include <stdio.h>

#include "flexmb/flexmb.h"

/* The computational path of a run: the scenario's options with the run options' solver and
 * assembly applied. A solver chosen without an assembly asks for a path that solves Z, so
 * the articulated default (which forms no Z) gives way to the composite assembly. */
struct fmb_run_options;
fmb_options fmb_run_path(const fmb_options *scenario, const struct fmb_run_options *ro);

/* Monotonic wall-clock time in seconds (for the reports' wall_s). */
double fmb_now_s(void);

/* Copy src (NULL: "") into dst of n bytes, truncated to fit: long messages are cut without
 * a format-truncation warning. */
void fmb_copy_bounded(char *dst, size_t n, const char *src);

/* Clear err and fill status, file, where and msg (each truncated to fit); returns st. */
fmb_status fmb_error_set(fmb_error *err, fmb_status st, const char *file, const char *where,
                         const char *msg);

/* The Euler-angle guard of fmb_step and of the SUNDIALS bridge: between the states from and
 * to, no free hinge's beta may pass through +-pi/2 (eq. 18 singular). FMB_ERR_NUMERIC with
 * err (may be NULL) naming the hinge and the time t, else FMB_OK. */
fmb_status fmb_euler_band_check(const fmb_model *m, const double *from, const double *to, double t,
                                fmb_error *err);

/* The columns of fmb_csv_columns, in its order. A driver with columns of its own numbers them
 * from FMB_COL_STANDARD_END on. */
enum {
  FMB_COL_T,   /* t */
  FMB_COL_Y,   /* a generalized coordinate (idx = iy) */
  FMB_COL_YD,  /* its rate */
  FMB_COL_P,   /* momentum_x/y/z (idx 0-2) */
  FMB_COL_L,   /* angmom_x/y/z */
  FMB_COL_EK,  /* energy_kinetic */
  FMB_COL_EE,  /* energy_elastic */
  FMB_COL_ET,  /* energy_total */
  FMB_COL_WI,  /* work_input */
  FMB_COL_WD,  /* work_damping */
  FMB_COL_EEP, /* ee_x/y/z (idx 0-2), ee_alpha/beta/gamma (idx 3-5) */
  FMB_COL_TIP, /* tip deflection of body idx */
  FMB_COL_TAU, /* hinge torque of coordinate idx: the driver's own (inputs, control law) */
  FMB_COL_STANDARD_END
};

/* Value of a column of kind FMB_COL_T to FMB_COL_TIP at the time and state of d, o being its
 * outputs (fmb_outputs_eval); 0 for any other kind. */
double fmb_column_value(const fmb_model *m, const fmb_data *d, const fmb_outputs *o, int kind,
                        int idx);

/* The vector columns among them: momentum_x/y/z, angmom_x/y/z and ee_x/y/z/alpha/beta/gamma.
 * 1 with *kind and *idx set if name is one of them, else 0. */
int fmb_column_parse_vector(const char *name, int *kind, int *idx);

/* Name of the tip-deflection column of body b: "tipN_y" for a body BN, "tip<name>_y" else. */
void fmb_tip_column_name(const fmb_model *m, int b, char *buf, size_t n);

/* The header row: the n names separated by commas, then a newline. */
void fmb_csv_write_header(FILE *fp, const char (*names)[FMB_NAME_MAX], int n);

/* Trim a CSV field in place (white space, surrounding double quotes); returns its start. */
char *fmb_csv_trim(char *s);

#endif /* FLEXMB_RUN_COMMON_H */
