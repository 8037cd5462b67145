/* The optional geometric-stiffness block of a modal file (docs/modal_format.md, "Geometric
 * stiffness"): the modal geometric stiffness matrices (s x s) of the unit load cases, the
 * twelve inertial ones of the floating frame and three forces per attachment point, read,
 * written and carried through the load transforms (keep k modes, rescale, mirror). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/modal_geometric.h"

const char *const fmb_modal_kg_names[FMB_MODAL_KG_INERTIAL] = {
    "omega_xx", "omega_yy", "omega_zz", "omega_xy", "omega_yz", "omega_zx",
    "alpha_x",  "alpha_y",  "alpha_z",  "accel_x",  "accel_y",  "accel_z"};
static const char *const force_names[3] = {"force_x", "force_y", "force_z"};

fmb_status fmb_modal_alloc_geometric(fmb_modal *m) {
  free(m->kg);
  int n = FMB_MODAL_KG_INERTIAL + 3 * (m->n_attach > 0 ? m->n_attach : 0);
  size_t s = m->n_modes > 0 ? (size_t)m->n_modes : 1;
  m->n_kg = 0;
  m->kg = calloc((size_t)n * s * s, sizeof(double));
  if (!m->kg)
    return FMB_ERR_NOMEM;
  m->n_kg = n;
  return FMB_OK;
}

void fmb_modal_free_geometric(fmb_modal *m) {
  free(m->kg);
  m->kg = NULL;
  m->n_kg = 0;
}

/* One s x s matrix: s rows of s numbers; the largest asymmetry is refused (a geometric
 * stiffness is the Hessian of a potential). */
static fmb_status read_matrix(const fmb_yaml *y, struct fy_node *n, int line, const char *field,
                              int s, double *out) {
  int count = 0;
  fmb_status st = fmb_yaml_seq(y, n, line, "geometric_stiffness", field, &count);
  if (st)
    return st;
  if (count != s)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, field, "expected %d rows (n_modes), found %d", s,
                         count);
  for (int r = 0; r < s; r++) {
    struct fy_node *row = fmb_yaml_item(n, r);
    char where[80];
    snprintf(where, sizeof where, "%s[%d]", field, r);
    if ((st = fmb_yaml_vec(y, row, fmb_yaml_line(row, line), where, "row", s, out + r * s)))
      return st;
  }
  double big = 0.0, worst = 0.0;
  int wi = 0, wj = 0;
  for (int i = 0; i < s * s; i++)
    big = fmax(big, fabs(out[i]));
  for (int i = 0; i < s; i++)
    for (int j = i + 1; j < s; j++)
      if (fabs(out[i * s + j] - out[j * s + i]) > worst)
        worst = fabs(out[i * s + j] - out[j * s + i]), wi = i, wj = j;
  if (worst > 1e-9 * big)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, field,
                         "the matrix is not symmetric: |K[%d][%d] - K[%d][%d]| = %.3g (largest "
                         "entry %.3g)",
                         wi, wj, wj, wi, worst, big);
  return FMB_OK;
}

static fmb_status read_forces(const fmb_yaml *y, struct fy_node *seq, int line, fmb_modal *m) {
  int count = 0, s = m->n_modes;
  fmb_status st = fmb_yaml_seq(y, seq, line, "geometric_stiffness", "attachments", &count);
  if (st)
    return st;
  if (count != m->n_attach)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "geometric_stiffness.attachments",
                         "expected %d entries (one per attachment), found %d", m->n_attach, count);
  for (int j = 0; j < count; j++) {
    struct fy_node *item = fmb_yaml_item(seq, j), *n;
    int iline = fmb_yaml_line(item, line), vline;
    char where[64], field[96];
    snprintf(where, sizeof where, "geometric_stiffness.attachments[%d]", j);
    if ((st = fmb_yaml_map(y, item, iline, where, "an attachment's load cases")) ||
        (st = fmb_yaml_check_keys(y, item, iline, where, force_names)))
      return st;
    for (int e = 0; e < 3; e++) {
      double *K = m->kg + (size_t)(FMB_MODAL_KG_INERTIAL + 3 * j + e) * s * s;
      snprintf(field, sizeof field, "%s.%s", where, force_names[e]);
      if ((st = fmb_yaml_require(y, item, iline, where, force_names[e], &n, &vline)) ||
          (st = read_matrix(y, n, vline, field, s, K)))
        return st;
    }
  }
  return FMB_OK;
}

fmb_status fmb_modal_read_geometric(const fmb_yaml *y, struct fy_node *root, fmb_modal *m) {
  static const char *keys[FMB_MODAL_KG_INERTIAL + 2];
  struct fy_node *g, *n;
  int line, vline, s = m->n_modes;
  fmb_status st;
  if (!(g = fmb_yaml_get(root, "geometric_stiffness", &line)))
    return FMB_OK;
  for (int l = 0; l < FMB_MODAL_KG_INERTIAL; l++)
    keys[l] = fmb_modal_kg_names[l];
  keys[FMB_MODAL_KG_INERTIAL] = "attachments";
  keys[FMB_MODAL_KG_INERTIAL + 1] = NULL;
  if ((st = fmb_yaml_map(y, g, line, "", "geometric_stiffness")) ||
      (st = fmb_yaml_check_keys(y, g, line, "geometric_stiffness", keys)))
    return st;
  if (fmb_modal_alloc_geometric(m))
    return fmb_yaml_fail(y, FMB_ERR_NOMEM, line, "geometric_stiffness", "out of memory");
  for (int l = 0; l < FMB_MODAL_KG_INERTIAL; l++) {
    char field[64];
    snprintf(field, sizeof field, "geometric_stiffness.%s", fmb_modal_kg_names[l]);
    if ((st = fmb_yaml_require(y, g, line, "geometric_stiffness", fmb_modal_kg_names[l], &n,
                               &vline)) ||
        (st = read_matrix(y, n, vline, field, s, m->kg + (size_t)l * s * s)))
      return st;
  }
  if ((n = fmb_yaml_get(g, "attachments", &vline)))
    return read_forces(y, n, vline, m);
  if (m->n_attach > 0)
    return fmb_yaml_fail(y, FMB_ERR_INPUT, line, "geometric_stiffness",
                         "attachments (the force load cases of the %d attachment points) is "
                         "required",
                         m->n_attach);
  return FMB_OK;
}

/* t has k <= m->n_modes modes: the leading k x k block of every matrix. */
fmb_status fmb_modal_truncate_geometric(fmb_modal *t, const fmb_modal *m) {
  if (!m->kg)
    return FMB_OK;
  if (fmb_modal_alloc_geometric(t))
    return FMB_ERR_NOMEM;
  int s = m->n_modes, k = t->n_modes;
  for (int l = 0; l < t->n_kg && l < m->n_kg; l++)
    for (int i = 0; i < k; i++)
      for (int j = 0; j < k; j++)
        t->kg[((size_t)l * k + i) * k + j] = m->kg[((size_t)l * s + i) * s + j];
  return FMB_OK;
}

/* Mode i scaled by c: row and column i of every matrix. */
void fmb_modal_scale_geometric(fmb_modal *m, int i, double c) {
  int s = m->n_modes;
  for (int l = 0; m->kg && l < m->n_kg; l++) {
    double *K = m->kg + (size_t)l * s * s;
    for (int j = 0; j < s; j++) {
      K[i * s + j] *= c;
      K[j * s + i] *= c;
    }
  }
}

/* Through z = 0 (x, y, z -> x, y, -z): a load case's matrix is the original one of the
 * mirrored load. A linear acceleration or force is a vector (its z case changes sign), an
 * angular acceleration an axial vector (its x and y cases change sign); the centrifugal load
 * of w_p w_q changes sign with w_p w_q (w axial: xz and yz). */
void fmb_modal_mirror_geometric(fmb_modal *m) {
  static const double sign[FMB_MODAL_KG_INERTIAL] = {1, 1, 1, 1, -1, -1, -1, -1, 1, 1, 1, -1};
  int s = m->n_modes;
  for (int l = 0; m->kg && l < m->n_kg; l++) {
    double c =
        l < FMB_MODAL_KG_INERTIAL ? sign[l] : ((l - FMB_MODAL_KG_INERTIAL) % 3 == 2 ? -1 : 1);
    double *K = m->kg + (size_t)l * s * s;
    for (int q = 0; c < 0 && q < s * s; q++)
      K[q] = -K[q];
  }
}

static void write_matrix(FILE *fp, const char *indent, const char *name, const double *K, int s,
                         void (*num)(FILE *, double)) {
  fprintf(fp, "%s%s: [", indent, name);
  for (int i = 0; i < s; i++) {
    fputs(i ? ", [" : "[", fp);
    for (int j = 0; j < s; j++) {
      if (j)
        fputs(", ", fp);
      num(fp, K[i * s + j]);
    }
    fputc(']', fp);
  }
  fputs("]\n", fp);
}

void fmb_modal_write_geometric(FILE *fp, const fmb_modal *m, void (*num)(FILE *, double)) {
  int s = m->n_modes;
  if (!m->kg)
    return;
  fprintf(fp, "geometric_stiffness:  # modal geometric stiffness of unit load cases (N m/m^2 "
              "per unit load)\n");
  for (int l = 0; l < FMB_MODAL_KG_INERTIAL; l++)
    write_matrix(fp, "  ", fmb_modal_kg_names[l], m->kg + (size_t)l * s * s, s, num);
  if (m->n_attach > 0)
    fprintf(fp, "  attachments:  # unit forces at each attachment point, x, y, z\n");
  for (int j = 0; j < m->n_attach; j++)
    for (int e = 0; e < 3; e++)
      write_matrix(fp, e ? "      " : "    - ", force_names[e],
                   m->kg + (size_t)(FMB_MODAL_KG_INERTIAL + 3 * j + e) * s * s, s, num);
}

int fmb_modal_geometric_finite(const fmb_modal *m) {
  size_t n = m->kg ? (size_t)m->n_kg * (size_t)m->n_modes * (size_t)m->n_modes : 0;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(m->kg[i]))
      return 0;
  return 1;
}
