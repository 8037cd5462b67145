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

#endif
