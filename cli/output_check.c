/* The CLI's check of an output path before a command writes it. */
#include "output_check.h"

#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

int fmb_cli_inputs_of(const char *path, const char *what, const fmb_scenario *sc,
                      fmb_file_list *l) {
  if (fmb_file_list_add(l, path, what) != 0)
    return -1;
  if (sc)
    return fmb_file_list_extend(l, sc->inputs);
  fmb_error err;
  fmb_model_spec *spec = fmb_model_spec_load(path, &err); /* its URDFs and modal files */
  int bad = spec ? fmb_spec_inputs(spec, l) : 0;
  fmb_model_spec_free(spec);
  return bad;
}

int fmb_cli_check_output(const char *out, const char *option, const fmb_file_list *inputs,
                         const fmb_file_list *outputs) {
  fmb_error err;
  if (fmb_output_check(out, option, inputs, outputs, &err) != FMB_OK)
    return fmb_cli_report(&err);
  return 0;
}

int fmb_cli_check_distinct(const char *const *paths, const char *const *options, int n) {
  fmb_error err;
  return fmb_output_distinct(paths, options, n, &err) != FMB_OK ? fmb_cli_report(&err) : 0;
}
