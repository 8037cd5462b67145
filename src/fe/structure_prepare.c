/* What follows the reading of a structure file (structure_file.c parses) before its mesh:
 * the section properties a tube's or a rectangle's dimensions give, a spring's axes from its
 * axis, the roles of the groups judged together, and the structure's release. */
#include <math.h>
#include <stdlib.h>

#include "structure.h"

#define FE_PI 3.14159265358979323846

/* Torsion constant of a b x h rectangle, a >= c the sides (Roark, Table 10.7 case 4):
 * J = a c^3 (1/3 - 0.21 (c/a) (1 - c^4 / (12 a^4))) */
static double rect_torsion(double b, double h) {
  double a = b > h ? b : h, c = b > h ? h : b, r = c / a;
  return a * c * c * c * (1.0 / 3.0 - 0.21 * r * (1.0 - r * r * r * r / 12.0));
}

void fe_section_tube(double D, double t, fe_beam_section *sec) {
  double d = D - 2.0 * t; /* A = pi (D^2 - d^2) / 4, I = pi (D^4 - d^4) / 64, J = 2 I */
  sec->area = FE_PI * (D * D - d * d) / 4.0;
  sec->iy = sec->iz = FE_PI * (D * D * D * D - d * d * d * d) / 64.0;
  sec->j = 2.0 * sec->iy;
}

void fe_section_rectangle(double b, double h, fe_beam_section *sec) {
  sec->area = b * h;
  sec->iy = b * h * h * h / 12.0; /* about y': int z'^2 dA */
  sec->iz = h * b * b * b / 12.0;
  sec->j = rect_torsion(b, h);
}

/* R's columns: a (normalized), then two normals to it */
void fe_axes_from(const double a[3], double R[9]) {
  double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), e1[3], e2[3], e3[3];
  for (int k = 0; k < 3; k++)
    e1[k] = a[k] / n;
  double t[3] = {0, 0, 0};
  t[fabs(e1[0]) < 0.9 ? 0 : 1] = 1.0;
  e3[0] = e1[1] * t[2] - e1[2] * t[1]; /* e1 x t */
  e3[1] = e1[2] * t[0] - e1[0] * t[2];
  e3[2] = e1[0] * t[1] - e1[1] * t[0];
  n = sqrt(e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2]);
  for (int k = 0; k < 3; k++)
    e3[k] /= n;
  e2[0] = e3[1] * e1[2] - e3[2] * e1[1]; /* e3 x e1 */
  e2[1] = e3[2] * e1[0] - e3[0] * e1[2];
  e2[2] = e3[0] * e1[1] - e3[1] * e1[0];
  for (int k = 0; k < 3; k++) {
    R[3 * k + 0] = e1[k];
    R[3 * k + 1] = e2[k];
    R[3 * k + 2] = e3[k];
  }
}

/* At most one hinge and one tip group; a free structure (no clamp, no hinge) is fine */
fmb_status fe_structure_check_roles(const fe_structure *s, fmb_error *err) {
  int hinge = -1, tip = -1;
  for (int i = 0; i < s->n_groups; i++) {
    const fe_sgroup *g = &s->groups[i];
    if (g->hinge && hinge >= 0)
      return fmb_errorf(err, FMB_ERR_INPUT, s->file, g->line, "groups",
                        "two hinge groups ('%s' and '%s'): the structure has one hinge point",
                        s->groups[hinge].name, g->name);
    if (g->tip && tip >= 0)
      return fmb_errorf(err, FMB_ERR_INPUT, s->file, g->line, "groups",
                        "two tip groups ('%s' and '%s')", s->groups[tip].name, g->name);
    hinge = g->hinge ? i : hinge;
    tip = g->tip ? i : tip;
    if (!(g->shell || g->beam || g->mass || g->spring || g->rigid || g->clamp || g->pin ||
          g->hinge || g->attach || g->tip || g->ignore))
      return fmb_errorf(err, FMB_ERR_INPUT, s->file, g->line, "groups",
                        "group '%s' has no role: give it shell, beam, mass, spring, rigid, "
                        "clamp, pin, hinge, attach, tip (or ignore: true)",
                        g->name);
  }
  return FMB_OK;
}

void fe_structure_free(fe_structure *s) {
  free(s->mat);
  free(s->groups);
  s->mat = NULL;
  s->groups = NULL;
  s->n_mat = s->n_groups = 0;
}
