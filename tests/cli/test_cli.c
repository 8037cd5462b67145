/* The flexmb CLI end to end (cli/, src/run/simulate.c): a paper scenario writes the required
 * columns and rows; bad input gives its message and exit code 2; a numerical failure gives
 * exit code 3 and keeps the rows computed in a ".partial" file, never a finished-looking CSV. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testshell.h"
#include "testutil.h"

static char out[8192];

/* run a shell command, capture stderr+stdout into out, return the exit code */
static int sh(const char *fmt, const char *a, const char *b) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, fmt, a, b);
  return tu_sh(cmd, "cli_out.txt", out, sizeof out);
}

static int count_lines(const char *path) {
  FILE *fp = fopen(path, "r");
  if (!fp)
    return -1;
  int n = 0, c;
  while ((c = fgetc(fp)) != EOF)
    n += c == '\n';
  fclose(fp);
  return n;
}

static void test_v1(void) {
  remove("v1.csv");
  int rc = sh("%s run %s/models/scenarios/V1.yaml -o v1.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 0);
  CHECK(count_lines("v1.csv") == 2002); /* header + 2001 rows */
  FILE *fp = fopen("v1.csv", "r");
  char hdr[8192] = "";
  if (fp) {
    if (!fgets(hdr, sizeof hdr, fp))
      hdr[0] = '\0';
    fclose(fp);
  }
  const char *req[] = {"t",          "x1",         "y1",
                       "z1",         "alpha1",     "beta1",
                       "gamma1",     "theta1",     "theta7",
                       "q2",         "q3",         "dx1",
                       "dtheta1",    "dq3",        "momentum_x",
                       "momentum_y", "momentum_z", "angmom_x",
                       "angmom_y",   "angmom_z",   "energy_kinetic"};
  for (size_t k = 0; k < sizeof req / sizeof *req; k++) {
    char pat[64];
    snprintf(pat, sizeof pat, ",%s,", req[k]);
    char line[8300];
    snprintf(line, sizeof line, ",%s", hdr);
    char *nl = strchr(line, '\n');
    if (nl)
      strcpy(nl, ",");
    CHECK(strstr(line, pat) != NULL);
  }
  remove("v2.csv");
  rc = sh("%s run %s/models/scenarios/V2.yaml -o v2.csv --dt 0.005 -q", FLEXMB_CLI,
          FLEXMB_SOURCE_DIR);
  CHECK(rc == 0);
  CHECK(count_lines("v2.csv") == 4002);
}

static void test_bad_input(void) {
  int rc = sh("%s run %s/no/such/scenario.yaml -o x.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2);
  CHECK(strstr(out, "scenario.yaml") != NULL);
  rc = sh("%s run --bogus %s", FLEXMB_CLI, "x");
  CHECK(rc == 2);
  rc = sh("%s frobnicate %s", FLEXMB_CLI, "");
  CHECK(rc == 2);
  /* a model with a negative mass: message names the file, the line and the body */
  tu_write_file("neg.yaml", "format: flexmb-model\nversion: 1\nname: neg\nbodies:\n"
                            "  - name: B1\n    mass: -3\n    inertia: [1, 1, 1]\n"
                            "hinges:\n  - name: H1\n    type: free\n    parent: B0\n"
                            "    child: B1\n    coords: [x1, y1, z1, alpha1, beta1, gamma1]\n");
  tu_write_file("neg_s.yaml", "format: flexmb-scenario\nversion: 1\nmodel: neg.yaml\n"
                              "t_final: 1\ndt: 0.01\n");
  rc = sh("%s run neg_s.yaml -o %s", FLEXMB_CLI, "neg.csv");
  CHECK(rc == 2);
  CHECK(strstr(out, "neg.yaml") != NULL);
  CHECK(strstr(out, "B1") != NULL);
  CHECK(strstr(out, "mass") != NULL);
  CHECK(access("neg.csv", F_OK) != 0);
}

static void test_numerical_failure(void) {
  /* a base tumbling into the Euler-angle singularity beta1 = pi/2 */
  tu_write_file("sing.yaml", "format: flexmb-model\nversion: 1\nname: one body\nbodies:\n"
                             "  - name: B1\n    mass: 10\n    inertia: [1, 2, 3]\n"
                             "hinges:\n  - name: H1\n    type: free\n    parent: B0\n"
                             "    child: B1\n    coords: [x1, y1, z1, alpha1, beta1, gamma1]\n");
  tu_write_file("sing_s.yaml", "format: flexmb-scenario\nversion: 1\nmodel: sing.yaml\n"
                               "t_final: 5\ndt: 0.01\ninitial: {dbeta1: 1.0}\n");
  remove("sing.csv");
  remove("sing.csv.partial");
  int rc = sh("%s run sing_s.yaml -o %s", FLEXMB_CLI, "sing.csv");
  CHECK(rc == 3);
  CHECK(strstr(out, "singularity") != NULL);
  CHECK(strstr(out, "t = ") != NULL);
  CHECK(strstr(out, "sing.csv.partial") != NULL);
  CHECK(access("sing.csv", F_OK) != 0);
  int n = count_lines("sing.csv.partial");
  CHECK(n > 100 && n < 200); /* beta reaches pi/2 near t = 1.57 s */
}

static void test_eval(void) {
  tu_write_file("states.csv", "t,theta1,theta2,dtheta1,a2_1,da11_2,tau_theta3\n"
                              "0,1.0471975511965976,1.5707963267948966,0.1,0.01,0.02,3\n"
                              "1,0.5,0.2,0,0,0,0\n");
  int rc = sh("%s eval %s/models/post_impact_flex.yaml states.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 0);
  CHECK(strncmp(out, "ddx1,ddy1,ddz1,ddalpha1", 23) == 0);
  CHECK(strstr(out, "dda12_3") != NULL);
  int lines = 0, commas = 0;
  for (const char *c = out; *c; c++)
    lines += *c == '\n', commas += *c == ',';
  CHECK(lines == 3);
  CHECK(commas == 3 * 28); /* 29 generalized accelerations per row */
  tu_write_file("states_bad.csv", "theta1,bogus\n1,2\n");
  rc = sh("%s eval %s/models/post_impact_flex.yaml states_bad.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2);
  CHECK(strstr(out, "bogus") != NULL);
}

int main(void) {
  RUN_CASE(test_eval());
  RUN_CASE(test_v1());
  RUN_CASE(test_bad_input());
  RUN_CASE(test_numerical_failure());
  TEST_MAIN_END();
}
