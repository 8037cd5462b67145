/* Benchmark of the structure path (docs/performance.md): a plate of about 20,000 nodes (a
 * 2.33 m x 8.88 m CFRP panel clamped at its root, 140 x 141 quadrilaterals: 19,881 nodes,
 * 119,000 DOFs) meshed by Gmsh and solved for 20 modes through fmb_fe_structure_modal. Not a
 * test: it prints the wall time of each stage it can see (the summary's CPU seconds and the
 * wall clock around the call). Usage: flexmb_bench_structure [DIR] (scratch folder, default
 * the current one). */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "flexmb/fe.h"
#include "flexmb/files.h"

static int write(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  if (!fp)
    return -1;
  fputs(text, fp);
  return fclose(fp);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : ".";
  char geo[512], yaml[512];
  snprintf(geo, sizeof geo, "%s/bench_plate.geo", dir);
  snprintf(yaml, sizeof yaml, "%s/bench_plate.yaml", dir);
  if (write(geo, "Point(1) = {-1.165, 0, 0}; Point(2) = {1.165, 0, 0};\n"
                 "Point(3) = {1.165, 0, 8.88}; Point(4) = {-1.165, 0, 8.88};\n"
                 "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n"
                 "Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};\n"
                 "Transfinite Curve{1, 3} = 141; Transfinite Curve{2, 4} = 141;\n"
                 "Transfinite Surface{1}; Recombine Surface{1};\n"
                 "Physical Surface(\"panel\") = {1}; Physical Curve(\"root\") = {1};\n") ||
      write(yaml, "format: flexmb-structure\nversion: 1\ngeo: bench_plate.geo\nmesh_size: 1\n"
                  "materials:\n  cfrp: {youngs: 8e9, poisson: 0.3, density: 30}\n"
                  "groups:\n  panel: {shell: {thickness: 0.025, material: cfrp}}\n"
                  "  root: {clamp: true}\nmodes: 20\n")) {
    fprintf(stderr, "cannot write in %s\n", dir);
    return 1;
  }
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  fmb_modal *md = NULL;
  fmb_fe_structure_summary sum;
  fmb_error err;
  memset(&err, 0, sizeof err);
  if (fmb_fe_structure_modal(yaml, 0, &md, &sum, &err) != FMB_OK) {
    fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.msg);
    return 1;
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  printf("structure bench: %d nodes, %d shells, %d DOFs, %d modes (%.4g .. %.4g Hz): "
         "wall %.2f s, CPU %.2f s\n",
         sum.n_nodes, sum.n_shells, sum.n_dof, sum.n_modes, sum.freq_hz[0],
         sum.freq_hz[sum.n_modes - 1], wall, sum.seconds);
  fmb_fe_structure_summary_free(&sum);
  fmb_modal_free(md);
  return 0;
}
