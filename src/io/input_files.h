/* Internal: the files a loaded model or scenario read, which no output may overwrite. */
#ifndef FLEXMB_IO_INPUT_FILES_H
#define FLEXMB_IO_INPUT_FILES_H

#include "flexmb/files.h"
#include "util/output_file.h"

/* Add the files spec was read from to l: its model file, its URDFs (spec->sources) and its
 * bodies' modal files. 0, or -1 when out of memory. */
int fmb_spec_inputs(const fmb_model_spec *spec, fmb_file_list *l);

/* fmb_model_load_warn with the load options opt (NULL: none), adding the files the model read
 * to inputs (NULL: not recorded). */
fmb_model *fmbi_model_load_inputs(const char *path, const fmb_load_options *opt, fmb_error *err,
                                  fmb_error **warnings, int *n_warnings, fmb_file_list *inputs);

#endif
