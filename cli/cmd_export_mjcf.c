/* flexmb export-mjcf MODEL.yaml -o model.xml [--dt S]: the rigid part of a model as MuJoCo
 * MJCF (fmb_mjcf_write, src/io/mjcf_export.c). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "flexmb/files.h"
#include "output_check.h"

static void export_usage(FILE *fp) {
  fprintf(fp,
          "usage: flexmb export-mjcf MODEL.yaml -o MODEL.xml [--dt S]\n\n"
          "Writes the rigid part of a model (format: flexmb-model; a scenario gives its model;\n"
          "a URDF file is its arm with the root link fixed at the world origin)\n"
          "as MuJoCo MJCF, loadable by MuJoCo 2.2 and later: the bodies after welding, named\n"
          "as in flexmb, with their mass, centroid and inertia about the centroid; the free\n"
          "hinge as a <freejoint/> (its qpos [r; quaternion], its angular velocity in the\n"
          "body frame), a revolute hinge as a hinge joint and a prismatic one as a slide\n"
          "joint along the hinge's axis (child frame) at the hinge point, with the hinge's\n"
          "damping (damping=) and limits (range=, limited=\"true\"). A flexible body is\n"
          "written as its undeformed rigid equivalent (modal coordinates 0), with a warning\n"
          "on stderr. Zero gravity, contacts off, integrator RK4. The bodies' geometry as\n"
          "massless geoms without contact (visual group 2, collision group 3): boxes,\n"
          "cylinders, spheres, and meshes whose files exist beside the URDF (STL, OBJ, MSH;\n"
          "the others, package:// ones included, are skipped with a warning); a body\n"
          "without geometry gets a box site of its equivalent-inertia box.\n"
          "\n"
          "  -o, --output FILE   the MJCF file to write\n"
          "  --dt S              the MJCF timestep (s), default 0.001\n"
          "\n"
          "exit codes: 0 success, 2 bad input (file:line), 4 I/O error (a file that cannot be\n"
          "read or written, with errno's text), 5 out of memory\n");
}

/* A part of the model the MJCF leaves out, as "flexmb export-mjcf: warning: FILE:LINE: ...". */
static void warn(const fmb_error *w, void *user) {
  (void)user;
  char buf[2048];
  fprintf(stderr, "flexmb export-mjcf: warning: %s\n", fmb_error_format(w, buf, sizeof buf));
}

/* Writes the file; a warning per flexible body. The exit code. */
static int export_model(const fmb_model *m, const char *model_path, const char *out,
                        const fmb_mjcf_options *o) {
  fmb_error err;
  if (fmb_mjcf_write(m, out, o, &err) != FMB_OK)
    return fmb_cli_report(&err);
  for (int b = 0; b < fmb_model_nbody(m); b++)
    if (fmb_model_body_nmodes(m, b) > 0)
      fprintf(stderr,
              "flexmb export-mjcf: warning: %s: body %s is flexible (%d modes): written as its "
              "undeformed rigid equivalent (mass %.6g kg), without its modes\n",
              model_path, fmb_model_body_name(m, b), fmb_model_body_nmodes(m, b),
              fmb_model_body_mass(m, b));
  return 0;
}

int fmb_cli_export_mjcf(int argc, char **argv) {
  enum { O_HELP, O_OUT, O_DT };
  static const fmb_cli_opt defs[] = {
      {"--help", "-h", FMB_CLI_FLAG}, {"--output", "-o", 1}, {"--dt", NULL, 1}};
  const char *model = NULL, *out = NULL;
  fmb_mjcf_options o;
  fmb_mjcf_options_default(&o);
  o.warn = warn;
  for (int i = 1; i < argc; i++) {
    int k;
    const char *v;
    int rc = fmb_cli_next_arg("export-mjcf", defs, 3, argc, argv, &i, &k, &v);
    if (rc)
      return rc;
    if (k == O_HELP) {
      export_usage(stdout);
      return 0;
    }
    if (k == O_OUT)
      out = v;
    else if (k == O_DT && (!fmb_cli_parse_double(v, &o.timestep) || !(o.timestep > 0)))
      return fmb_cli_bad_value("export-mjcf", "--dt", "a step > 0 (s)", v);
    else if (k < 0 && model) {
      fprintf(stderr, "flexmb export-mjcf: unexpected argument '%s' (one model file)\n", v);
      return 2;
    } else if (k < 0)
      model = v;
  }
  if (!model || !out) {
    fprintf(stderr,
            "flexmb export-mjcf: %s (flexmb export-mjcf MODEL.yaml -o MODEL.xml; see "
            "--help)\n",
            model ? "no output file given (-o)" : "no model file given");
    return 2;
  }
  fmb_model *m;
  fmb_scenario *sc;
  int rc = fmb_cli_load_model_source("export-mjcf", model, &m, &sc);
  if (rc)
    return rc;
  fmb_file_list *in = fmb_file_list_new(); /* what the model read: never written over */
  if (!in || fmb_cli_inputs_of(model, sc ? "the scenario itself" : "the model itself", sc, in))
    rc = fmb_cli_nomem("export-mjcf", "the list of input files");
  if (!rc)
    rc = fmb_cli_check_output(out, "-o", in, NULL);
  fmb_file_list_free(in);
  if (!rc)
    rc = export_model(m, model, out, &o);
  if (sc)
    fmb_scenario_free(sc);
  else
    fmb_model_free(m);
  return rc;
}
