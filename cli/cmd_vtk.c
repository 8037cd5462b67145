/* flexmb vtk MODEL.yaml RUN.csv -o DIR [--every K] [--deform-scale S]: the VTK frames of an
 * existing run (flexmb/vtk.h), from the coordinates of its CSV rows, without rerunning. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "flexmb/compare.h"
#include "flexmb/files.h"
#include "flexmb/vtk.h"

static void vtk_usage(FILE *fp) {
  fprintf(fp, "usage: flexmb vtk MODEL.yaml RUN.csv -o DIR [--every K] [--deform-scale S]\n\n"
              "Writes the VTK files of a run for ParaView (docs/visualization.md) from its CSV:\n"
              "at every K-th row (default 1) the bodies (rigid shapes, flexible bodies deformed\n"
              "by their modes) and the markers (end-effector path, body frames), and\n"
              "DIR/scene.pvd with the rows' times; the same files as `flexmb run --vtk DIR`.\n"
              "MODEL is the run's model file, its scenario (format: flexmb-scenario) or a URDF\n"
              "file (its root link fixed at the world origin); the CSV\n"
              "must hold t and every position coordinate of the model (x1 ... gamma1, q2, a2_1,\n"
              "...); other columns are read past.\n"
              "\n"
              "  -o, --output DIR      the folder to write (made if missing)\n"
              "  --every K             a frame at every K-th row (default 1)\n"
              "  --deform-scale S      elastic displacements drawn S times (default 1)\n"
              "\n"
              "exit codes: 0 success, 2 bad input (file:line), 4 I/O error, 5 out of memory\n");
}

/* The CSV's columns checked against m as flexmb eval checks them (a run of another model is
 * refused), then the column of each position coordinate of m into col[nq]; the exit code. */
static int map_columns(const fmb_model *m, const fmb_trace *tr, int *col) {
  const char **names = malloc(sizeof *names * (size_t)(tr->ncols > 0 ? tr->ncols : 1));
  if (!names)
    return fmb_cli_nomem("vtk", "columns");
  for (int c = 0; c < tr->ncols; c++)
    names[c] = tr->names[c];
  fmb_error err;
  fmb_error_clear(&err);
  fmb_status st = fmb_cli_columns_check(m, tr->path, 0, names, tr->ncols, &err);
  free(names);
  if (st)
    return fmb_cli_report(&err);
  for (int k = 0; k < fmb_model_nq(m); k++) {
    const char *name = fmb_model_state_name(m, k);
    if ((col[k] = fmb_trace_find(tr, name)) < 0) {
      fprintf(stderr,
              "flexmb vtk: %s: no column '%s', a position coordinate of the model '%s' (the "
              "CSV must be a run of this model with its coordinates)\n",
              tr->path, name, fmb_model_name(m));
      return 2;
    }
  }
  return 0;
}

/* Every K-th row of tr as a frame; the exit code. */
static int write_frames(const fmb_model *m, const fmb_trace *tr, const char *dir, int every,
                        const fmb_vtk_options *vo) {
  fmb_error err;
  fmb_error_clear(&err);
  int nq = fmb_model_nq(m), rc = 0;
  int *col = malloc(sizeof(int) * (size_t)(nq > 0 ? nq : 1));
  fmb_data *d = col ? fmb_data_create(m, NULL, &err) : NULL;
  if (!d) {
    free(col);
    return col ? fmb_cli_report(&err) : fmb_cli_nomem("vtk", dir);
  }
  fmb_vtk_writer *w = NULL;
  if (!(rc = map_columns(m, tr, col))) {
    w = fmb_vtk_writer_open(dir, vo, tr->nrows / every + 2, &err);
    if (!w || fmb_vtk_writer_model(w, m, NULL, &err) != FMB_OK)
      rc = fmb_cli_report(&err);
  }
  fmb_outputs o;
  for (long r = 0; !rc && r < tr->nrows; r += every) {
    const double *row = tr->v + r * tr->ncols;
    double *s = fmb_data_state(d);
    memset(s, 0, sizeof(double) * (size_t)fmb_model_nstate(m));
    for (int k = 0; k < nq; k++)
      s[k] = row[col[k]];
    fmb_data_set_time(d, row[tr->tcol]);
    if (fmb_outputs_eval(m, d, &o, &err) != FMB_OK || fmb_vtk_writer_frame(w, d, NULL, &err))
      rc = fmb_cli_report(&err);
  }
  long frames = w ? fmb_vtk_writer_frames(w) : 0;
  if (w && fmb_vtk_writer_close(w, &err) != FMB_OK && !rc)
    rc = fmb_cli_report(&err);
  if (!rc)
    printf("flexmb vtk: %ld frames in %s (%s/scene.pvd)\n", frames, dir, dir);
  fmb_data_free(d);
  free(col);
  return rc;
}

int fmb_cli_vtk(int argc, char **argv) {
  enum { O_HELP, O_OUT, O_EVERY, O_SCALE };
  static const fmb_cli_opt defs[] = {{"--help", "-h", FMB_CLI_FLAG},
                                     {"--output", "-o", 1},
                                     {"--every", NULL, 1},
                                     {"--deform-scale", NULL, 1}};
  const char *pos[2] = {NULL, NULL}, *out = NULL;
  int npos = 0, every = 1;
  fmb_vtk_options vo;
  fmb_vtk_options_default(&vo);
  for (int i = 1; i < argc; i++) {
    int k;
    const char *v;
    int rc = fmb_cli_next_arg("vtk", defs, 4, argc, argv, &i, &k, &v);
    if (rc)
      return rc;
    if (k == O_HELP)
      return vtk_usage(stdout), 0;
    if (k == O_OUT)
      out = v;
    else if (k == O_EVERY && !fmb_cli_parse_int(v, 1, 1 << 30, &every))
      return fmb_cli_bad_value("vtk", "--every", "a whole number >= 1", v);
    else if (k == O_SCALE && (!fmb_cli_parse_double(v, &vo.deform_scale) || vo.deform_scale < 0))
      return fmb_cli_bad_value("vtk", "--deform-scale", "a number >= 0", v);
    else if (k < 0 && npos == 2) {
      fprintf(stderr, "flexmb vtk: unexpected argument '%s' (a model and a CSV)\n", v);
      return 2;
    } else if (k < 0)
      pos[npos++] = v;
  }
  if (npos < 2 || !out) {
    fprintf(stderr, "flexmb vtk: %s (flexmb vtk MODEL.yaml RUN.csv -o DIR; see --help)\n",
            npos < 2 ? "a model file and a run's CSV are needed" : "no output folder given (-o)");
    return 2;
  }
  fmb_model *m;
  fmb_scenario *sc;
  int rc = fmb_cli_load_model_source("vtk", pos[0], &m, &sc);
  if (rc)
    return rc;
  fmb_error err;
  fmb_error_clear(&err);
  fmb_trace *tr = fmb_trace_load(pos[1], &err);
  rc = tr ? write_frames(m, tr, out, every, &vo) : fmb_cli_report(&err);
  fmb_trace_free(tr);
  if (sc)
    fmb_scenario_free(sc);
  else
    fmb_model_free(m);
  return rc;
}
