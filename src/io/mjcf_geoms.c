/* The bodies' geometry in the MJCF (fmb_model_geom, after welding: each shape in the frame of
 * the compiled body that carries it, which is the MJCF body's frame). flexmb's sizes are full
 * ones, MuJoCo's halves: a box of edges (a, b, c) is size="a/2 b/2 c/2", a cylinder of radius r
 * and length L (along its z, as in MuJoCo) size="r L/2", a sphere size="r". Every geom is
 * massless and makes no contact (density="0" contype="0" conaffinity="0"): the dynamics stay
 * those of the <inertial>s (inertiafromgeom="false"). Visual shapes are in group 2, collision
 * shapes in group 3. A mesh is written as <mesh file> (an absolute path; the scale on the
 * asset) when its file, relative to the file that named it (the URDF), exists and is one
 * MuJoCo reads (STL, OBJ, MSH); otherwise it is skipped with a warning. */
#define _POSIX_C_SOURCE 200809L /* realpath */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "io/mjcf_internal.h"
#include "util/errors.h"

/* The file of mesh g, resolved relative to the directory of g->file, as an absolute path in
 * out; 0 and the reason in why if MuJoCo cannot have it. */
static int mesh_file(const fmb_geom *g, char out[FMB_PATH_MAX], char *why, size_t nwhy) {
  const char *f = g->mesh;
  if (!strncmp(f, "package://", 10)) {
    snprintf(why, nwhy,
             "a package:// path names a ROS package, which flexmb cannot resolve: give the file "
             "relative to the URDF");
    return 0;
  }
  if (!strncmp(f, "file://", 7))
    f += 7;
  const char *dot = strrchr(f, '.');
  if (!dot || (strcasecmp(dot, ".stl") && strcasecmp(dot, ".obj") && strcasecmp(dot, ".msh"))) {
    snprintf(why, nwhy, "MuJoCo reads STL, OBJ and MSH meshes only");
    return 0;
  }
  char rel[2 * FMB_PATH_MAX];
  const char *slash = strrchr(g->file, '/');
  if (f[0] == '/' || !slash)
    snprintf(rel, sizeof rel, "%s", f);
  else
    snprintf(rel, sizeof rel, "%.*s/%s", (int)(slash - g->file), g->file, f);
  char abs[PATH_MAX];
  if (!realpath(rel, abs) || strlen(abs) >= FMB_PATH_MAX) {
    snprintf(why, nwhy, "no file %s", rel);
    return 0;
  }
  memcpy(out, abs, strlen(abs) + 1);
  return 1;
}

void fmbi_mjcf_put_assets(FILE *fp, const fmb_model *m, const fmb_mjcf_options *o) {
  int any = 0;
  for (int k = 0; k < fmb_model_ngeom(m); k++) {
    const fmb_geom *g = fmb_model_geom(m, k);
    char path[FMB_PATH_MAX], why[2 * FMB_PATH_MAX + 64];
    if (g->kind != FMB_GEOM_MESH)
      continue;
    if (!mesh_file(g, path, why, sizeof why)) {
      if (o->warn) {
        fmb_error w;
        fmb_errorf(&w, FMB_ERR_INPUT, g->file, g->line, g->body, "mesh '%s' is not exported (%s)",
                   g->mesh, why);
        w.status = FMB_OK;
        o->warn(&w, o->warn_user);
      }
      continue;
    }
    if (!any++)
      fprintf(fp, "  <asset>\n");
    fprintf(fp, "    <mesh name=\"mesh%d\" file=\"", k);
    fmbi_mjcf_put_name(fp, path);
    fprintf(fp, "\" scale=\"");
    fmbi_mjcf_put3(fp, g->size);
    fprintf(fp, "\"/>\n");
  }
  if (any)
    fprintf(fp, "  </asset>\n");
}

/* One geom: type and size (MuJoCo's half sizes), or 0 for a mesh MuJoCo cannot have. */
static int put_geom(FILE *fp, const fmb_geom *g, int k, int ind) {
  char path[FMB_PATH_MAX], why[2 * FMB_PATH_MAX + 64], a[32], b[32], c[32];
  if (g->kind == FMB_GEOM_MESH && !mesh_file(g, path, why, sizeof why))
    return 0;
  double q[4];
  fmbi_mjcf_mat_to_quat(g->R, q);
  fprintf(fp, "%*s<geom name=\"", ind, "");
  fmbi_mjcf_put_name(fp, g->body);
  fprintf(fp, "_g%d\" type=\"%s\" ", k,
          g->kind == FMB_GEOM_BOX        ? "box"
          : g->kind == FMB_GEOM_CYLINDER ? "cylinder"
          : g->kind == FMB_GEOM_SPHERE   ? "sphere"
                                         : "mesh");
  if (g->kind == FMB_GEOM_BOX)
    fprintf(fp, "size=\"%s %s %s\"", fmbi_mjcf_num(a, 0.5 * g->size[0]),
            fmbi_mjcf_num(b, 0.5 * g->size[1]), fmbi_mjcf_num(c, 0.5 * g->size[2]));
  else if (g->kind == FMB_GEOM_CYLINDER)
    fprintf(fp, "size=\"%s %s\"", fmbi_mjcf_num(a, g->size[0]), fmbi_mjcf_num(b, 0.5 * g->size[1]));
  else if (g->kind == FMB_GEOM_SPHERE)
    fprintf(fp, "size=\"%s\"", fmbi_mjcf_num(a, g->size[0]));
  else
    fprintf(fp, "mesh=\"mesh%d\"", k);
  fprintf(fp, " pos=\"");
  fmbi_mjcf_put3(fp, g->pos);
  fprintf(fp, "\" quat=\"%s ", fmbi_mjcf_num(a, q[0]));
  fmbi_mjcf_put3(fp, q + 1);
  fprintf(fp, "\" group=\"%d\" density=\"0\" contype=\"0\" conaffinity=\"0\"",
          g->collision ? 3 : 2);
  if (g->rgba[0] != 0 || g->rgba[1] != 0 || g->rgba[2] != 0 || g->rgba[3] != 0) {
    fprintf(fp, " rgba=\"");
    fmbi_mjcf_put3(fp, g->rgba);
    fprintf(fp, " %s\"", fmbi_mjcf_num(a, g->rgba[3]));
  }
  fprintf(fp, "/>\n");
  return 1;
}

int fmbi_mjcf_put_geoms(FILE *fp, const fmb_model *m, int b, int ind) {
  int n = 0;
  for (int k = 0; k < fmb_model_ngeom(m); k++)
    if (fmb_model_geom_body(m, k) == b)
      n += put_geom(fp, fmb_model_geom(m, k), k, ind);
  return n;
}
