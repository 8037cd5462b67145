/* The optional geometric-stiffness block of a modal file (docs/modal_format.md, "Geometric
 * stiffness"): the modal geometric stiffness matrices (s x s) of the unit load cases, the
 * twelve inertial ones of the floating frame and three forces per attachment point: the
 * reader (its lifecycle and transforms are modal.c's, its writer modal_write.c's). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/modal_geometric.h"
#include "io/modal_read.h"

const char *const fmbi_modal_kg_names[FMB_MODAL_KG_INERTIAL] = {
    "omega_xx", "omega_yy", "omega_zz", "omega_xy", "omega_yz", "omega_zx",
    "alpha_x",  "alpha_y",  "alpha_z",  "accel_x",  "accel_y",  "accel_z"};
const char *const fmbi_modal_force_names[4] = {"force_x", "force_y", "force_z", NULL};

/* One s x s matrix: s rows of s numbers, symmetric (fmbi_modal_check_symmetric). */
static fmb_status read_matrix(const fmbi_yaml *y, struct fy_node *n, int line, const char *field,
                              int s, double *out) {
  int count = 0;
  fmb_status st = fmbi_yaml_seq(y, n, line, "geometric_stiffness", field, &count);
  if (st)
    return st;
  if (count != s)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, field, "expected %d rows (n_modes), found %d", s,
                          count);
  for (int r = 0; r < s; r++) {
    struct fy_node *row = fmbi_yaml_item(n, r);
    char where[80];
    snprintf(where, sizeof where, "%s[%d]", field, r);
    if ((st = fmbi_yaml_vec(y, row, fmbi_yaml_line(row, line), where, "row", s, out + r * s)))
      return st;
  }
  return fmbi_modal_check_symmetric(out, s, y->file, line, field, y->err);
}

static fmb_status read_forces(const fmbi_yaml *y, struct fy_node *seq, int line, fmb_modal *m) {
  int count = 0, s = m->n_modes;
  fmb_status st = fmbi_yaml_seq(y, seq, line, "geometric_stiffness", "attachments", &count);
  if (st)
    return st;
  if (count != m->n_attach)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "geometric_stiffness.attachments",
                          "expected %d entries (one per attachment), found %d", m->n_attach, count);
  for (int j = 0; j < count; j++) {
    struct fy_node *item = fmbi_yaml_item(seq, j), *n;
    int iline = fmbi_yaml_line(item, line), vline;
    char where[64], field[96];
    snprintf(where, sizeof where, "geometric_stiffness.attachments[%d]", j);
    if ((st = fmbi_yaml_map(y, item, iline, where, "an attachment's load cases")) ||
        (st = fmbi_yaml_check_keys(y, item, iline, where, fmbi_modal_force_names)))
      return st;
    for (int e = 0; e < 3; e++) {
      double *K = m->kg + (size_t)(FMB_MODAL_KG_INERTIAL + 3 * j + e) * s * s;
      snprintf(field, sizeof field, "%s.%s", where, fmbi_modal_force_names[e]);
      if ((st = fmbi_yaml_require(y, item, iline, where, fmbi_modal_force_names[e], &n, &vline)) ||
          (st = read_matrix(y, n, vline, field, s, K)))
        return st;
    }
  }
  return FMB_OK;
}

fmb_status fmbi_modal_read_geometric(const fmbi_yaml *y, struct fy_node *root, fmb_modal *m) {
  static const char *keys[FMB_MODAL_KG_INERTIAL + 2];
  struct fy_node *g, *n;
  int line, vline, s = m->n_modes;
  fmb_status st;
  if (!(g = fmbi_yaml_get(root, "geometric_stiffness", &line)))
    return FMB_OK;
  for (int l = 0; l < FMB_MODAL_KG_INERTIAL; l++)
    keys[l] = fmbi_modal_kg_names[l];
  keys[FMB_MODAL_KG_INERTIAL] = "attachments";
  keys[FMB_MODAL_KG_INERTIAL + 1] = NULL;
  if ((st = fmbi_yaml_map(y, g, line, "", "geometric_stiffness")) ||
      (st = fmbi_yaml_check_keys(y, g, line, "geometric_stiffness", keys)))
    return st;
  if (fmb_modal_alloc_geometric(m))
    return fmbi_yaml_fail(y, FMB_ERR_NOMEM, line, "geometric_stiffness", "out of memory");
  for (int l = 0; l < FMB_MODAL_KG_INERTIAL; l++) {
    char field[64];
    snprintf(field, sizeof field, "geometric_stiffness.%s", fmbi_modal_kg_names[l]);
    if ((st = fmbi_yaml_require(y, g, line, "geometric_stiffness", fmbi_modal_kg_names[l], &n,
                                &vline)) ||
        (st = read_matrix(y, n, vline, field, s, m->kg + (size_t)l * s * s)))
      return st;
  }
  if ((n = fmbi_yaml_get(g, "attachments", &vline)))
    return read_forces(y, n, vline, m);
  if (m->n_attach > 0)
    return fmbi_yaml_fail(y, FMB_ERR_INPUT, line, "geometric_stiffness",
                          "attachments (the force load cases of the %d attachment points) is "
                          "required",
                          m->n_attach);
  return FMB_OK;
}
