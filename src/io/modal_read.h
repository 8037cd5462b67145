/* Modal data loading (internal; see modal_file.c). */
#ifndef FLEXMB_MODAL_READ_H
#define FLEXMB_MODAL_READ_H

#include "engine/modal_internal.h"
#include "flexmb/files.h"

/* fmb_modal_load with the bulk tables (nodes, modes) read straight from the text when fast
 * is 1 (what fmb_modal_load does) or through the YAML document when 0; the two give the same
 * data and the same messages (tests/test_modal_file.c compares them). judge 1 makes the
 * physical checks of fmb_modal_check (what fmb_modal_load does); the model loader passes 0 and
 * leaves them to fmb_model_compile, which makes them with the body named. */
fmb_modal *fmbi_modal_load_path(const char *path, const fmb_modal_load_options *opt, int fast,
                                int judge, fmb_error *err);

/* The transforms of a load are the type's (engine/modal_internal.h). */

/* The mass-normalization rule of docs/modal_format.md on modes just read (modal_load_checks.c):
 * with opt->normalize each mode is first rescaled to unit modal mass; then the largest
 * |sum_k m_k Phi_k^T Phi_k - I| must be within opt->norm_tol. The rule is defined by positive
 * node masses: data with another mass are left as they are, for fmb_modal_check to reject.
 * A failure is located at file:line, field "modes". */
fmb_status fmbi_modal_check_normalization(fmb_modal *m, const fmb_modal_load_options *opt,
                                          const char *file, int line, fmb_error *err);

/* A geometric-stiffness matrix K (s x s, row-major) read at file:line as field must be
 * symmetric to 1e-9 of its largest entry (it is the Hessian of a potential). */
fmb_status fmbi_modal_check_symmetric(const double *K, int s, const char *file, int line,
                                      const char *field, fmb_error *err);

#endif
