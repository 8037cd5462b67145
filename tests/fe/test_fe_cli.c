/* `flexmb modal` (cli/cmd_modal.c, compiled into this test): options, exit codes, the
 * modal data file and the JSON summary, bit-for-bit regeneration. */
#define FLEXMB_HAVE_FE 1
#include "../../cli/args.c" /* the command-line parser cmd_modal.c uses */
#include "../../cli/cmd_modal.c"
#include "../../cli/cmd_structure.c"
#include "../../cli/cmd_beam.c"
#include "../../cli/output_check.c" /* the outputs' checks they use */

#include "testutil.h"

int fmb_cli_report(const fmb_error *err) {
  char buf[2048];
  fprintf(stderr, "flexmb: %s\n", fmb_error_format(err, buf, sizeof buf));
  return err->status == FMB_OK ? 0 : (int)err->status;
}

static int run(const char *line) {
  char buf[2048], *argv[64];
  int argc = 0;
  snprintf(buf, sizeof buf, "%s", line);
  for (char *tok = strtok(buf, " "); tok && argc < 63; tok = strtok(NULL, " "))
    argv[argc++] = tok;
  argv[argc] = NULL;
  return fmb_cli_modal(argc, argv);
}

static char *slurp(const char *path, long *n) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return NULL;
  fseek(fp, 0, SEEK_END);
  *n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *s = malloc((size_t)*n + 1);
  if (s && fread(s, 1, (size_t)*n, fp) != (size_t)*n) {
    free(s);
    s = NULL;
  }
  if (s)
    s[*n] = '\0';
  fclose(fp);
  return s;
}

#define WING "modal --length 8.88 --width 2.33 --thickness 0.025 --density 30 --youngs 8e9 "

int main(void) {
  CHECK(run("modal --help") == 0);
  CHECK(run("modal --width 2 --thickness 0.01 --density 30 --youngs 8e9") == 2);
  CHECK(run(WING "--bc clamped") == 2);
  CHECK(run(WING "--bc root-segment:") == 2);
  CHECK(run(WING "--mesh 8by32") == 2);
  CHECK(run(WING "--mesh 0x32") == 2);
  CHECK(run(WING "--modes 0") == 2);
  CHECK(run(WING "--thickness -1") == 2);
  CHECK(run(WING "--poisson abc") == 2);
  CHECK(run(WING "--bogus 1") == 2);
  CHECK(run(WING "--modes 3 --damping 0.1,0.2") == 2);
  CHECK(run(WING "--mesh 8x32 --bc root-segment:0.1 --quiet") == 2);
  CHECK(run(WING "--mesh 7x32 --bc point --quiet") == 2);
  CHECK(run(WING "--mesh 8x32 --hinge 0,1,0 -o fe_cli_bad.yaml --quiet") == 2);
  CHECK(run(WING "--mesh 8x32 --quiet -o /nonexistent-dir/x.yaml") == 4);
  CHECK(run(WING "--mesh 8x32 --attach 0,8.88 --quiet -o fe_cli_bad.yaml") == 2);
  CHECK(run(WING "--mesh 8x32 --attach 0.1,0,8.88 --quiet -o fe_cli_bad.yaml") == 2);
  CHECK(run(WING "--mesh 8x32 --attach 0,0,8.88 --attach=0,0,8.88 --quiet -o fe_cli_bad.yaml") ==
        2);
  remove("fe_cli_bad.yaml");

  /* a run with every output, then the same run again: identical bytes */
  const char *cmd = WING "--mesh 8x32 --modes 3 --damping 0.01 --quiet -o fe_cli_wing.yaml "
                         "--summary-json fe_cli_wing.json";
  CHECK(run(cmd) == 0);
  long n1 = 0, n2 = 0, nj = 0;
  char *f1 = slurp("fe_cli_wing.yaml", &n1);
  CHECK(run(cmd) == 0);
  char *f2 = slurp("fe_cli_wing.yaml", &n2);
  CHECK(f1 && f2 && n1 == n2 && n1 > 0 && memcmp(f1, f2, (size_t)n1) == 0);
  CHECK(f1 && strstr(f1, "generator: \"flexmb modal --length 8.88") != NULL);
  char *js = slurp("fe_cli_wing.json", &nj);
  CHECK(js && strstr(js, "\"frequencies_hz\": [") && strstr(js, "\"mode_types\": [\"bending\"") &&
        strstr(js, "\"residuals\": [") && strstr(js, "\"table3_hz\""));
  fmb_error err;
  memset(&err, 0, sizeof err);
  fmb_modal_load_options lo;
  fmb_modal_load_options_default(&lo);
  fmb_modal *md = fmb_modal_load("fe_cli_wing.yaml", &lo, &err);
  CHECK(md != NULL);
  if (md) {
    CHECK(md->n_nodes == 9 * 33 && md->n_modes == 3);
    CHECK(md->zeta[2] == 0.01);
    CHECK_NEAR(md->freq_hz[0], 0.85, 0.01);
    fmb_modal_free(md);
  }
  /* attachments at the tip and at mid-length, on the root edge (clamped: zero) */
  CHECK(run(WING "--mesh 8x32 --modes 3 --quiet --attach 0,0,8.88 --attach=-1.165,0,4.44 "
                 "--attach 0.29125,0,0 -o fe_cli_wing.yaml") == 0);
  md = fmb_modal_load("fe_cli_wing.yaml", &lo, &err);
  CHECK(md != NULL && md->n_attach == 3);
  if (md && md->n_attach == 3) {
    int kt = 32 * 9 + 4, ok = 1;
    CHECK(md->attach_point[2] == 8.88 && md->attach_point[3] == -1.165);
    for (int i = 0; i < 3; i++)
      for (int a = 0; a < 3; a++) {
        ok &= md->attach_phi_t[a * 3 + i] == md->phi[(kt * 3 + a) * 3 + i];
        ok &= md->attach_phi_t[18 + a * 3 + i] == 0.0 && md->attach_phi_r[18 + a * 3 + i] == 0.0;
        ok &= md->attach_phi_r[9 * (a % 3) + 3 + i] == 0.0; /* no drilling rotation */
      }
    CHECK(ok);
    CHECK(md->attach_phi_r[0] < 0.0); /* theta_x = -dw/dz < 0: the first mode rises to the tip */
  }
  fmb_modal_free(md);
  /* mirrored file for B3: every z <= 0 */
  CHECK(run(WING "--mesh 8x32 --modes 3 --mirror z --bc free --modes 8 --quiet "
                 "-o fe_cli_wing.yaml") == 0);
  md = fmb_modal_load("fe_cli_wing.yaml", &lo, &err);
  CHECK(md != NULL);
  if (md) {
    int ok = 1;
    for (int k = 0; k < md->n_nodes; k++)
      ok &= md->node_pos[3 * k + 2] <= 0.0;
    CHECK(ok);
    CHECK(md->freq_hz[0] == 0.0 && md->freq_hz[5] == 0.0 && md->freq_hz[6] > 1.0);
    fmb_modal_free(md);
  }
  free(f1);
  free(f2);
  free(js);
  remove("fe_cli_wing.yaml");
  remove("fe_cli_wing.json");
  TEST_MAIN_END();
}
