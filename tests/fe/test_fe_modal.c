/* From FE modes to the engine's modal data (spec conventions §5, docs/modal_format.md):
 * lumped masses summing to rho L w c, mass normalization to 1e-10, hinge matrices,
 * attachments, the z mirror, file round trip and bit-for-bit reproducibility. */
#include <stdlib.h>

#include "fe_test.h"
#include "flexmb/files.h"

static double own_normalization_error(const fmb_modal *md) {
  int s = md->n_modes;
  double worst = 0.0;
  for (int i = 0; i < s; i++)
    for (int j = 0; j < s; j++) {
      double g = 0.0;
      for (int k = 0; k < md->n_nodes; k++)
        for (int a = 0; a < 3; a++)
          g += md->node_mass[k] * md->phi[(k * 3 + a) * s + i] * md->phi[(k * 3 + a) * s + j];
      worst = fmax(worst, fabs(g - (i == j)));
    }
  return worst;
}

static void test_clamped_wing(void) {
  double L = 8.88, w = 2.33, c = 0.025, rho = 30.0;
  fmb_fe_modes *r = fe_test_wing(0, 8, 32, FMB_FE_BC_ROOT_CLAMPED, 0, 5);
  CHECK(r != NULL);
  if (!r)
    return;
  double total = 0.0;
  for (int n = 0; n < r->n_nodes; n++)
    total += r->node_mass[n];
  CHECK_NEAR(total, rho * L * w * c, 1e-13 * rho * L * w * c);
  double tip[3] = {0.0, 0.0, L}, root[3] = {0, 0, 0};
  int kt = fmb_fe_find_node(r, tip, 0.0); /* exactly a node */
  CHECK(kt >= 0);
  CHECK(fmb_fe_normalization_error(r) < 1e-10);

  double zeta[5] = {0.01, 0.02, 0.0, 0.0, 0.05};
  fmb_modal *md = NULL, *mm = NULL;
  fmb_error err;
  memset(&err, 0, sizeof err);
  CHECK(fmb_fe_to_modal(r, root, zeta, 0, &md, &err) == FMB_OK);
  CHECK(fmb_fe_to_modal(r, root, zeta, 1, &mm, &err) == FMB_OK);
  if (!md || !mm)
    return;
  double e1 = fmb_modal_normalization_error(md), e2 = own_normalization_error(md);
  printf("mass normalization error: %.2e (library) %.2e (test)\n", e1, e2);
  CHECK(e1 < 1e-10 && e2 < 1e-10);
  CHECK(own_normalization_error(mm) < 1e-10);
  for (int i = 0; i < 3 * 5; i++) /* root clamped: the hinge fitting does not move */
    CHECK(md->phi_t[i] == 0.0 && md->phi_r[i] == 0.0);
  for (int i = 0; i < 5; i++) {
    CHECK(md->zeta[i] == zeta[i]);
    CHECK(md->freq_hz[i] == r->freq_hz[i]);
  }
  /* bending modes: pure out-of-plane translation at the tip */
  CHECK(md->phi[(kt * 3 + 0) * 5 + 0] == 0.0 && md->phi[(kt * 3 + 2) * 5 + 0] == 0.0);
  CHECK(md->phi[(kt * 3 + 1) * 5 + 0] > 0.0);
  /* mirror: z and Phi_z change sign, the rest is untouched */
  CHECK(mm->node_pos[3 * kt + 2] == -L);
  for (int k = 0; k < md->n_nodes; k++)
    for (int i = 0; i < 5; i++) {
      CHECK(mm->phi[(k * 3 + 1) * 5 + i] == md->phi[(k * 3 + 1) * 5 + i]);
      CHECK(mm->phi[(k * 3 + 2) * 5 + i] == -md->phi[(k * 3 + 2) * 5 + i]);
    }

  /* round trip through the file format; mirroring at load equals mirroring at write */
  char path[] = "fe_modal_roundtrip.fmbmodal.yaml";
  CHECK(fmb_modal_write(path, md, "test_fe_modal", &err) == FMB_OK);
  fmb_modal_load_options lo;
  fmb_modal_load_options_default(&lo);
  fmb_modal *back = fmb_modal_load(path, &lo, &err);
  CHECK(back != NULL);
  lo.mirror_z = 1;
  fmb_modal *backm = fmb_modal_load(path, &lo, &err);
  CHECK(backm != NULL);
  if (back && backm) {
    CHECK(back->n_nodes == md->n_nodes && back->n_modes == 5);
    int same = 1, samem = 1;
    for (size_t i = 0; i < (size_t)md->n_nodes * 15; i++) {
      same &= back->phi[i] == md->phi[i];
      samem &= backm->phi[i] == mm->phi[i];
    }
    for (int i = 0; i < 3 * md->n_nodes; i++)
      samem &= backm->node_pos[i] == mm->node_pos[i];
    CHECK(same);
    CHECK(samem);
  }
  remove(path);
  fmb_modal_free(back);
  fmb_modal_free(backm);
  fmb_modal_free(md);
  fmb_modal_free(mm);
  /* hinge point off the plate */
  double off[3] = {0.0, 0.1, 0.0};
  fmb_modal *bad = NULL;
  CHECK(fmb_fe_to_modal(r, off, NULL, 0, &bad, &err) == FMB_ERR_INPUT && bad == NULL);
  /* reproducible bit for bit */
  fmb_fe_modes *r2 = fe_test_wing(0, 8, 32, FMB_FE_BC_ROOT_CLAMPED, 0, 5);
  CHECK(r2 != NULL);
  if (r2) {
    CHECK(memcmp(r->shape, r2->shape, sizeof(double) * 5 * 5 * (size_t)r->n_nodes) == 0);
    CHECK(memcmp(r->freq_hz, r2->freq_hz, sizeof(double) * 5) == 0);
  }
  fmb_fe_modes_free(r2);
  fmb_fe_modes_free(r);
}

static void test_free_hinge(void) {
  /* free plate: each rigid-body mode moves node k by phi_t + phi_r x s_k, with phi_t, phi_r
   * the hinge matrices at the root centre (in-plane rotation included) */
  double L = 8.88;
  fmb_fe_modes *r = fe_test_wing(0, 8, 32, FMB_FE_BC_FREE, 0, 6);
  CHECK(r != NULL);
  if (!r)
    return;
  double root[3] = {0, 0, 0};
  fmb_modal *md = NULL;
  fmb_error err;
  memset(&err, 0, sizeof err);
  CHECK(fmb_fe_to_modal(r, root, NULL, 0, &md, &err) == FMB_OK);
  if (!md)
    return;
  double worst = 0.0, scale = 0.0;
  for (int i = 0; i < 6; i++)
    for (int k = 0; k < md->n_nodes; k++) {
      const double *s = md->node_pos + 3 * k;
      double t[3] = {md->phi_t[i], md->phi_t[6 + i], md->phi_t[12 + i]};
      double o[3] = {md->phi_r[i], md->phi_r[6 + i], md->phi_r[12 + i]};
      double u[3] = {t[0] + o[1] * s[2] - o[2] * s[1], t[1] + o[2] * s[0] - o[0] * s[2],
                     t[2] + o[0] * s[1] - o[1] * s[0]};
      for (int a = 0; a < 3; a++) {
        worst = fmax(worst, fabs(u[a] - md->phi[(k * 3 + a) * 6 + i]));
        scale = fmax(scale, fabs(md->phi[(k * 3 + a) * 6 + i]));
      }
    }
  printf("free plate rigid modes vs hinge matrices: worst %.2e of %.2e (L = %g)\n", worst, scale,
         L);
  CHECK(worst < 1e-6 * scale);
  fmb_modal_free(md);
  fmb_fe_modes_free(r);
}

/* Attachments (docs/fe_modal.md §5): at the tip of a cantilever, phi_t is the tip node's
 * mode shape exactly and phi_r = (theta_x, 0, theta_z) the plate's rotation vector, which
 * (thin plate, Kirchhoff limit) is (-dw/dz, 0, dw/dx) from the translational shapes. */
static void test_attachments(void) {
  double L = 8.88, w = 2.33;
  int nx = 8, nz = 128, nnx = nx + 1, s = 5;
  fmb_fe_modes *r = fe_test_wing(0, nx, nz, FMB_FE_BC_ROOT_CLAMPED, 0, s);
  CHECK(r != NULL);
  if (!r)
    return;
  double root[3] = {0, 0, 0}, pts[6] = {0.0, 0.0, L, w / 2, 0.0, L / 2};
  fmb_modal *md = NULL, *mm = NULL;
  fmb_error err;
  memset(&err, 0, sizeof err);
  CHECK(fmb_fe_to_modal_attach(r, root, NULL, 2, pts, 0, &md, &err) == FMB_OK);
  CHECK(fmb_fe_to_modal_attach(r, root, NULL, 2, pts, 1, &mm, &err) == FMB_OK);
  if (!md || !mm)
    return;
  CHECK(md->n_attach == 2 && mm->n_attach == 2);
  int kt = fmb_fe_find_node(r, pts, 0.0), km = fmb_fe_find_node(r, pts + 3, 1e-9 * L);
  CHECK(kt == nz * nnx + nx / 2 && km >= 0);
  const double *T = md->attach_phi_t, *R = md->attach_phi_r, *Tm = T + 3 * s;
  int exact = 1, drill = 1;
  for (int i = 0; i < s; i++)
    for (int a = 0; a < 3; a++) {
      exact &= T[a * s + i] == md->phi[(kt * 3 + a) * s + i];
      exact &= Tm[a * s + i] == md->phi[(km * 3 + a) * s + i];
      drill &= R[s + i] == 0.0 && R[3 * s + s + i] == 0.0;
    }
  CHECK(exact); /* the tip node's mode shape, bit for bit */
  CHECK(drill); /* no drilling DOF: written 0 */
  CHECK(md->attach_point[2] == L && md->attach_point[3] == w / 2 && md->attach_point[5] == L / 2);

  /* slopes of w from the written translational shapes (second-order one-sided in z along
   * x = 0, central in x along the tip edge) */
  double b = L / nz, a = w / nx;
  for (int i = 0; i < s; i++) {
    const double *sh = r->shape + (size_t)i * r->n_nodes * 5;
#define W(n) sh[(n)*5 + 1]
    double dwdz = (3.0 * W(kt) - 4.0 * W(kt - nnx) + W(kt - 2 * nnx)) / (2.0 * b);
    double dwdx = (W(kt + 1) - W(kt - 1)) / (2.0 * a);
#undef W
    double tx = R[i], tz = R[2 * s + i], scale = fmax(fabs(dwdz), fabs(dwdx));
    printf("mode %d (%s): theta_x %.6g vs -dw/dz %.6g, theta_z %.6g vs dw/dx %.6g\n", i + 1,
           fmb_fe_mode_type_name(r->type[i]), tx, -dwdz, tz, dwdx);
    CHECK(fabs(tx + dwdz) <= 1e-2 * scale);
    CHECK(fabs(tz - dwdx) <= 1e-2 * scale);
    if (r->type[i] == FMB_FE_MODE_BENDING) {
      CHECK(fabs(dwdz) > 0.1 * fabs(T[s + i])); /* a real slope, not a rounding test */
      CHECK(fabs(tx + dwdz) <= 1e-2 * fabs(dwdz));
    }
  }

  /* mirror: point z, phi_t z-row and phi_r x, y rows change sign (axial vectors) */
  int mir = 1;
  for (int j = 0; j < 2; j++) {
    mir &= mm->attach_point[3 * j + 2] == -md->attach_point[3 * j + 2];
    mir &= mm->attach_point[3 * j] == md->attach_point[3 * j];
    for (int i = 0; i < s; i++) {
      const double *t0 = md->attach_phi_t + 3 * s * j, *t1 = mm->attach_phi_t + 3 * s * j;
      const double *r0 = md->attach_phi_r + 3 * s * j, *r1 = mm->attach_phi_r + 3 * s * j;
      mir &= t1[i] == t0[i] && t1[s + i] == t0[s + i] && t1[2 * s + i] == -t0[2 * s + i];
      mir &= r1[i] == -r0[i] && r1[s + i] == -r0[s + i] && r1[2 * s + i] == r0[2 * s + i];
      /* the mirrored attachment is the mirrored node's shape */
      mir &= t1[2 * s + i] == mm->phi[(kt * 3 + 2) * s + i] || j == 1;
    }
  }
  CHECK(mir);

  /* round trip through the file format */
  char path[] = "fe_modal_attach.fmbmodal.yaml";
  CHECK(fmb_modal_write(path, md, "test_fe_modal", &err) == FMB_OK);
  fmb_modal *back = fmb_modal_load(path, NULL, &err);
  CHECK(back != NULL && back->n_attach == 2);
  if (back && back->n_attach == 2) {
    CHECK(memcmp(back->attach_point, md->attach_point, 6 * sizeof(double)) == 0);
    CHECK(memcmp(back->attach_phi_t, md->attach_phi_t, 6 * (size_t)s * sizeof(double)) == 0);
    CHECK(memcmp(back->attach_phi_r, md->attach_phi_r, 6 * (size_t)s * sizeof(double)) == 0);
  }
  remove(path);
  fmb_modal_free(back);
  fmb_modal_free(md);
  fmb_modal_free(mm);

  /* not a node: the message names the nearest; two points at one node */
  double off[3] = {0.1, 0.0, L}, twice[6] = {0.0, 0.0, L, 0.0, 0.0, L * (1 + 1e-13)};
  fmb_modal *bad = NULL;
  CHECK(fmb_fe_to_modal_attach(r, root, NULL, 1, off, 0, &bad, &err) == FMB_ERR_INPUT && !bad);
  CHECK(strstr(err.msg, "not a mesh node") && strstr(err.msg, "nearest node is") &&
        strstr(err.msg, "(0, 0, 8.88)"));
  printf("%s: %s\n", err.where, err.msg);
  CHECK(fmb_fe_to_modal_attach(r, root, NULL, 2, twice, 0, &bad, &err) == FMB_ERR_INPUT && !bad);
  CHECK(strstr(err.msg, "same mesh node") != NULL);
  fmb_fe_modes_free(r);

  /* free plate: in the rigid rotations about x and z every attachment rotates with the hinge */
  r = fe_test_wing(0, 8, 32, FMB_FE_BC_FREE, 0, 6);
  CHECK(r != NULL);
  if (!r)
    return;
  double tip[3] = {0.0, 0.0, L};
  CHECK(fmb_fe_to_modal_attach(r, root, NULL, 1, tip, 0, &md, &err) == FMB_OK);
  if (md) {
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < 6; i++)
      for (int k = 0; k < 3; k += 2) {
        worst = fmax(worst, fabs(md->attach_phi_r[k * 6 + i] - md->phi_r[k * 6 + i]));
        scale = fmax(scale, fabs(md->phi_r[k * 6 + i]));
      }
    printf("free plate: tip attachment vs hinge rotations, worst %.2e of %.2e\n", worst, scale);
    CHECK(scale > 0.0 && worst < 1e-6 * scale);
  }
  fmb_modal_free(md);
  fmb_fe_modes_free(r);
}

int main(void) {
  RUN_CASE(test_clamped_wing());
  RUN_CASE(test_free_hinge());
  RUN_CASE(test_attachments());
  TEST_MAIN_END();
}
