/* libFuzzer harness: a modal data file (fmb_modal_load), differential: the loader reads the
 * bulk tables (nodes, modes) straight from the text, and the same file read wholly through
 * the YAML document (fmbi_modal_load_path with fast = 0) must give the same outcome, the same
 * data bit for bit, or the same error. Then with normalization, a mode count and mirroring. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "fuzz_common.h"
#include "io/modal_read.h"

static int same(const double *a, const double *b, size_t n) {
  return n == 0 || (a && b && !memcmp(a, b, n * sizeof *a));
}

static int same_modal(const fmb_modal *a, const fmb_modal *b) {
  if (a->n_nodes != b->n_nodes || a->n_modes != b->n_modes || a->n_attach != b->n_attach)
    return 0;
  size_t nn = (size_t)a->n_nodes, s = (size_t)a->n_modes, na = (size_t)a->n_attach;
  return same(a->node_pos, b->node_pos, 3 * nn) && same(a->node_mass, b->node_mass, nn) &&
         same(a->phi, b->phi, 3 * nn * s) && same(a->freq_hz, b->freq_hz, s) &&
         same(a->zeta, b->zeta, s) && same(a->phi_t, b->phi_t, 3 * s) &&
         same(a->phi_r, b->phi_r, 3 * s) && same(a->hinge_point, b->hinge_point, 3) &&
         same(a->attach_point, b->attach_point, 3 * na) &&
         same(a->attach_phi_t, b->attach_phi_t, 3 * na * s) &&
         same(a->attach_phi_r, b->attach_phi_r, 3 * na * s);
}

static void differ(const char *what, const fmb_error *a, const fmb_error *b) {
  char x[2048], y[2048];
  fprintf(stderr,
          "fuzz: fmb_modal_load: fast and document paths differ (%s)\n  fast: %s\n  doc:  %s\n",
          what, a ? fmb_error_format(a, x, sizeof x) : "ok",
          b ? fmb_error_format(b, y, sizeof y) : "ok");
  abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[FMB_PATH_MAX];
  fmb_error ea, eb;
  fuzz_write(FUZZ_MODAL, data, size, path);
  fmb_modal *a = fmb_modal_load(path, NULL, &ea);
  fmb_modal *b = fmbi_modal_load_path(path, NULL, 0, 1, &eb);
  if (!a)
    fuzz_check_failure("fmb_modal_load", &ea, path, data, size);
  if (!b)
    fuzz_check_failure("fmb_modal_load (document)", &eb, path, data, size);
  if (!a != !b)
    differ(a ? "only the document path failed" : "only the fast path failed", a ? NULL : &ea,
           b ? NULL : &eb);
  if (a && !same_modal(a, b))
    differ("the data", NULL, NULL);
  if (!a && (ea.status != eb.status || ea.line != eb.line || strcmp(ea.msg, eb.msg)))
    differ("the error", &ea, &eb);
  fmb_modal_free(a);
  fmb_modal_free(b);

  fmb_modal_load_options opt;
  fmb_modal_load_options_default(&opt);
  opt.normalize = 1;
  opt.n_modes = size % 3; /* 0, 1 or 2 modes */
  opt.mirror_z = 1;
  fmb_modal *c = fmb_modal_load(path, &opt, &ea);
  if (!c)
    fuzz_check_failure("fmb_modal_load (normalize, n_modes, mirror)", &ea, path, data, size);
  fmb_modal_free(c);
  return 0;
}
