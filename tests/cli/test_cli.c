/* The flexmb CLI end to end (cli/, src/run/simulate.c): a paper scenario writes the required
 * columns and rows; bad input gives its message and exit code 2; a numerical failure gives
 * exit code 3 and keeps the rows computed in a ".partial" file, never a finished-looking CSV. */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testshell.h"
#include "testutil.h"

static char out[1 << 17];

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
  /* a file that cannot be read is an I/O error (exit 4) with errno's text */
  int rc = sh("%s run %s/no/such/scenario.yaml -o x.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 4);
  CHECK(strstr(out, "scenario.yaml") != NULL);
  CHECK(strstr(out, "No such file or directory") != NULL);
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

/* The values of column name in rows 0 and 1 of a CSV file (0 if not found) */
static int csv_column(const char *path, const char *name, double v[2]) {
  FILE *fp = fopen(path, "r");
  if (!fp)
    return 0;
  static char line[1 << 16];
  int col = -1, c = 0, row = -1, found = 0;
  while (fgets(line, sizeof line, fp) && row < 2) {
    char *save = NULL;
    c = 0;
    for (char *tok = strtok_r(line, ",\n", &save); tok; tok = strtok_r(NULL, ",\n", &save), c++)
      if (row < 0 && !strcmp(tok, name))
        col = c;
      else if (row >= 0 && c == col)
        v[row] = strtod(tok, NULL), found++;
    row++;
  }
  fclose(fp);
  return found == 2;
}

/* A run's CSV is a states file: its output columns are read past, its torques used; the
 * accelerations eval gives at t = 0 are the slope of the run's rates over the first step. */
static void test_eval_run_csv(void) {
  int rc = sh("%s run %s/models/scenarios/V1.yaml --t-final 0.02 --dt 0.001 -o ev.csv -q",
              FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 0);
  rc = tu_sh("(" FLEXMB_CLI " eval " FLEXMB_SOURCE_DIR
             "/models/pre_impact_rigid.yaml ev.csv > ev_dd.csv)",
             "cli_out.txt", out, sizeof out);
  CHECK(rc == 0);
  CHECK(count_lines("ev_dd.csv") == 22); /* header + 21 rows */
  const char *coords[3] = {"theta2", "theta3", "x1"};
  for (int k = 0; k < 3; k++) {
    char dn[32], ddn[32];
    double rate[2] = {0, 0}, acc[2] = {0, 0};
    snprintf(dn, sizeof dn, "d%s", coords[k]);
    snprintf(ddn, sizeof ddn, "dd%s", coords[k]);
    CHECK(csv_column("ev.csv", dn, rate) && csv_column("ev_dd.csv", ddn, acc));
    double slope = (rate[1] - rate[0]) / 0.001;
    CHECK(acc[0] != 0 && fabs(slope - acc[0]) < 1e-2 * fabs(acc[0]));
  }
  /* an unknown name is still an error, with the closest one */
  tu_write_file("ev_bad.csv", "t,theta1,momentun_x\n0,1,2\n");
  rc = sh("%s eval %s/models/pre_impact_rigid.yaml ev_bad.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2);
  CHECK(strstr(out, "ev_bad.csv:1:") != NULL && strstr(out, "did you mean 'momentum_x'?") != NULL);
  /* a NUL byte inside a row: refused at its line, not the rest of the line lost */
  FILE *fp = fopen("ev_nul.csv", "wb");
  if (fp) {
    fwrite("t,theta1\n0,1\n1,2\0,3\n", 1, 20, fp);
    fclose(fp);
  }
  rc = sh("%s eval %s/models/pre_impact_rigid.yaml ev_nul.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2);
  CHECK(strstr(out, "ev_nul.csv:3: a NUL byte at character 4") != NULL);
  /* the output not written (a full disk) is an I/O error with errno's text */
  rc = sh("(%s eval %s/models/pre_impact_rigid.yaml ev.csv > /dev/full)", FLEXMB_CLI,
          FLEXMB_SOURCE_DIR);
  CHECK(rc == 4);
  CHECK(strstr(out, "No space left on device") != NULL);
}

/* A model of 600 links (606 coordinates): its run's CSV has 1824 columns, more than any
 * fixed table of fields held (the first 1024 were kept, the rates of the last links lost).
 * eval reads every one: the accelerations from the whole CSV are those from its t and dq601
 * columns alone (the state at t = 0: the last link turning, its centre off the axis). */
static void test_eval_wide(void) {
  FILE *fp = fopen("wide_chain.yaml", "w");
  if (!fp)
    return;
  fprintf(fp, "format: flexmb-model\nversion: 1\nname: chain\nbodies:\n"
              "  - {name: B1, mass: 50, inertia: [5, 5, 5]}\n");
  for (int i = 2; i <= 601; i++)
    fprintf(fp, "  - {name: B%d, mass: 1, inertia: [0.1, 0.1, 0.02], com: [0.1, 0, 0]}\n", i);
  fprintf(fp, "hinges:\n  - {name: H1, type: free, parent: B0, child: B1, coords: [x1, y1, z1, "
              "alpha1, beta1, gamma1]}\n");
  for (int i = 2; i <= 601; i++)
    fprintf(fp,
            "  - {name: H%d, type: revolute, parent: B%d, child: B%d, D0: E, p: [0, 0, 0.5], "
            "a: [0, 0, 0.25], coord: q%d}\n",
            i, i - 1, i, i);
  fclose(fp);
  tu_write_file("wide_s.yaml", "format: flexmb-scenario\nversion: 1\nmodel: wide_chain.yaml\n"
                               "t_final: 0.02\ndt: 0.01\ninitial: {dq601: 0.1}\n");
  int rc = sh("%s run wide_s.yaml -o %s -q", FLEXMB_CLI, "wide_run.csv");
  CHECK(rc == 0);
  double dq[2] = {0, 0};
  CHECK(csv_column("wide_run.csv", "dq601", dq) && dq[0] == 0.1);
  tu_write_file("wide_two.csv", "t,dq601\n0,0.10000000000000001\n");
  static char all[sizeof out], two[sizeof out];
  rc = sh("%s eval wide_chain.yaml %s", FLEXMB_CLI, "wide_run.csv");
  CHECK(rc == 0);
  snprintf(all, sizeof all, "%s", out);
  rc = sh("%s eval wide_chain.yaml %s", FLEXMB_CLI, "wide_two.csv");
  CHECK(rc == 0);
  snprintf(two, sizeof two, "%s", out);
  CHECK(strncmp(all, "ddx1,", 5) == 0 && strstr(all, ",ddq601\n") != NULL);
  char *row0 = strchr(all, '\n'), *row1 = row0 ? strchr(row0 + 1, '\n') : NULL;
  CHECK(row1 != NULL);
  if (row1) { /* the header and the first row are the same, and not all zero */
    size_t n = (size_t)(row1 - all) + 1;
    CHECK(strlen(two) == n && !strncmp(all, two, n));
    CHECK(strchr(row0, 'e') != NULL); /* a value like -2.5e-06 */
  }
  int lines = 0;
  for (const char *c = all; *c; c++)
    lines += *c == '\n';
  CHECK(lines == 4);
}

/* A file's format: decides the command */
static void test_format_decides(void) {
  remove("fmt_cap.csv");
  int rc = sh("%s run %s/models/scenarios/capture.yaml --t-final 0.05 -o fmt_cap.csv -q",
              FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 0); /* a capture scenario runs as flexmb capture runs it */
  FILE *fp = fopen("fmt_cap.csv", "r");
  char hdr[8192] = "";
  if (fp) {
    if (!fgets(hdr, sizeof hdr, fp))
      hdr[0] = '\0';
    fclose(fp);
  }
  CHECK(strstr(hdr, ",phase,contact_depth,") != NULL);
  rc = sh("%s capture %s/models/scenarios/V1.yaml -o fmt_x.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2);
  CHECK(strstr(out, "V1.yaml:5: this is a scenario (format: flexmb-scenario)") != NULL);
  CHECK(strstr(out, "run it with flexmb run") != NULL);
  rc = sh("%s eval %s/models/scenarios/V1.yaml ev.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2);
  CHECK(strstr(out, "flexmb eval takes a model file") != NULL);
  CHECK(strstr(out, "/models/scenarios/../pre_impact_rigid.yaml STATES.csv") != NULL);
  rc = sh("%s run %s/models/pre_impact_rigid.yaml -o fmt_x.csv", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2);
  CHECK(strstr(out, "this is a model file") != NULL);
}

/* Every command reads its options the same strict way */
static void test_strict_options(void) {
  int rc = sh("%s bench --reps 100abc %s", FLEXMB_CLI, "");
  CHECK(rc == 2);
  CHECK(strstr(out, "--reps needs a whole number from 1 to 100000000, got '100abc'") != NULL);
  rc = sh("%s bench --reps=4294967297 %s", FLEXMB_CLI, "");
  CHECK(rc == 2);
  rc = sh("%s bench --rep 5 %s", FLEXMB_CLI, "");
  CHECK(rc == 2);
  CHECK(strstr(out, "did you mean '--reps'?") != NULL);
  rc = sh("%s bench --chain-modes %s", FLEXMB_CLI, "");
  CHECK(rc == 2);
  CHECK(strstr(out, "option '--chain-modes' needs a value") != NULL);
  rc = sh("%s eval --hlep %s", FLEXMB_CLI, "");
  CHECK(rc == 2);
  CHECK(strstr(out, "did you mean '--help'?") != NULL);
  rc = sh("%s rnu %s", FLEXMB_CLI, "x");
  CHECK(rc == 2);
  CHECK(strstr(out, "did you mean 'run'?") != NULL);
}

/* bench on a failing scenario names it and why, and leaves no temporary folder */
static void test_bench_failure(void) {
  char scen[4096];
  snprintf(scen, sizeof scen,
           "format: flexmb-scenario\nversion: 1\nmodel: %s/models/pre_impact_rigid.yaml\n"
           "t_final: 40\ndt: 10\ninitial: {dtheta1: 1}\n",
           FLEXMB_SOURCE_DIR);
  tu_write_file("bench_fail.yaml", scen);
  int rc = tu_sh("rm -rf bench_tmp && mkdir bench_tmp && TMPDIR=$PWD/bench_tmp " FLEXMB_CLI
                 " bench bench_fail.yaml --reps 20",
                 "cli_out.txt", out, sizeof out);
  CHECK(rc == 3);
  CHECK(strstr(out, "flexmb bench: scenario bench_fail.yaml, the default (articulated) path") !=
        NULL);
  rc = tu_sh("rmdir bench_tmp", "cli_out.txt", NULL, 0); /* fails unless empty */
  CHECK(rc == 0);
}

/* flexmb info: the JSON parses and holds the model; its dt_max_guard is the run's own guard
 * (a step 1 % above it is refused by flexmb run, 1 % below accepted); its columns are those
 * of a run's CSV. */
static void test_info(void) {
  int rc = sh("(%s info %s/models/scenarios/V3.yaml --json > info_v3.json)", FLEXMB_CLI,
              FLEXMB_SOURCE_DIR);
  CHECK(rc == 0);
  rc = sh("python3 -c 'import json, math; d = json.load(open(\"info_v3.json\")); "
          "assert len(d[\"bodies\"]) == 12 and len(d[\"hinges\"]) == 12; "
          "assert len(d[\"coordinates\"]) == 29 and d[\"coordinates\"][6] == \"q2\"; "
          "assert sum(len(b[\"modes\"]) for b in d[\"bodies\"]) == 12; "
          "assert abs(d[\"f_max_hz\"] * 2 * math.pi - d[\"omega_max_rad_s\"]) < 1e-9; "
          "assert abs(d[\"dt_max_stable\"] * d[\"omega_max_rad_s\"] - 2 * math.sqrt(2)) < 1e-12; "
          "print(\"%%.17g\" %% d[\"dt_max_guard\"]); print(\",\".join(d[\"columns\"]))'%s",
          "", "");
  CHECK(rc == 0);
  char dtg[64] = "", *cols = strchr(out, '\n');
  snprintf(dtg, sizeof dtg, "%.*s", cols ? (int)(cols - out) : 0, out);
  double g = atof(dtg);
  CHECK(g > 0.01 && g < 0.1);
  char hi[64], lo[64];
  snprintf(hi, sizeof hi, "%.17g", 1.01 * g);
  snprintf(lo, sizeof lo, "%.17g", 0.99 * g);
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "%s run %s/models/scenarios/V3.yaml --t-final 0.1 -q -o info_run.csv",
           FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  char colbuf[8192] = "";
  if (cols)
    snprintf(colbuf, sizeof colbuf, "%s", cols + 1);
  rc = sh("%s --dt %s", cmd, hi);
  CHECK(rc == 2 && strstr(out, "highest vibration of the coupled system") != NULL);
  rc = sh("%s --dt %s", cmd, lo);
  CHECK(rc == 0);
  FILE *fp = fopen("info_run.csv", "r");
  char hdr[8192] = "";
  if (fp) {
    if (!fgets(hdr, sizeof hdr, fp))
      hdr[0] = '\0';
    fclose(fp);
  }
  CHECK(hdr[0] && !strcmp(hdr, colbuf));
  /* a rigid model file: its zero state, no vibration, the table */
  rc = sh("%s info %s/models/pre_impact_rigid.yaml", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 0 && strstr(out, "no modal coordinates") != NULL);
  CHECK(strstr(out, "  H4       revolute  B1       B4 ") != NULL);
  rc = sh("%s info %s/models/pre_impact_rigid.yaml --json | python3 -c 'import json, sys; "
          "d = json.load(sys.stdin); assert d[\"dt_max_stable\"] is None and d[\"f_max_hz\"] == 0'",
          FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 0);
  rc = sh("%s info %s/models/pre_impact_rigid.yaml --jsn", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2 && strstr(out, "did you mean '--json'?") != NULL);
  rc = sh("%s info no_such_model.yaml%s", FLEXMB_CLI, "");
  CHECK(rc == 4);
  rc = sh("%s info %s/models/wings/robot_wing.fmbmodal.yaml", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2 && strstr(out, "this is a modal data file") != NULL);
}

/* flexmb export-mjcf: a warning per flexible body, the file written; bad options refused */
static void test_export_mjcf(void) {
  remove("exp_v3.xml");
  int rc =
      sh("%s export-mjcf %s/models/scenarios/V3.yaml -o exp_v3.xml", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 0);
  int warnings = 0;
  for (const char *p = out; (p = strstr(p, "is flexible (3 modes)")) != NULL; p++)
    warnings++;
  CHECK(warnings == 4);
  CHECK(count_lines("exp_v3.xml") > 20);
  rc = sh("python3 -c 'import xml.etree.ElementTree as E; r = E.parse(\"exp_v3.xml\").getroot(); "
          "assert len(r.findall(\".//body\")) == 12 and len(r.findall(\".//freejoint\")) == 1; "
          "assert r.find(\"option\").get(\"timestep\") == \"0.001\"'%s%s",
          "", "");
  CHECK(rc == 0);
  rc = sh("%s export-mjcf %s/models/pre_impact_rigid.yaml --dt 0.02 -o exp_v1.xml", FLEXMB_CLI,
          FLEXMB_SOURCE_DIR);
  CHECK(rc == 0 && out[0] == '\0'); /* a rigid model: no warning */
  rc = sh("%s export-mjcf %s/models/pre_impact_rigid.yaml", FLEXMB_CLI, FLEXMB_SOURCE_DIR);
  CHECK(rc == 2 && strstr(out, "no output file given (-o)") != NULL);
  rc = sh("%s export-mjcf %s/models/pre_impact_rigid.yaml --dt 0 -o x.xml", FLEXMB_CLI,
          FLEXMB_SOURCE_DIR);
  CHECK(rc == 2 && strstr(out, "--dt needs a step > 0 (s), got '0'") != NULL);
  rc = sh("%s export-mjcf %s/models/pre_impact_rigid.yaml -o no_such_dir/x.xml", FLEXMB_CLI,
          FLEXMB_SOURCE_DIR);
  CHECK(rc == 4 && strstr(out, "No such file or directory") != NULL);
}

int main(void) {
  RUN_CASE(test_eval());
  RUN_CASE(test_eval_run_csv());
  RUN_CASE(test_eval_wide());
  RUN_CASE(test_format_decides());
  RUN_CASE(test_strict_options());
  RUN_CASE(test_bench_failure());
  RUN_CASE(test_info());
  RUN_CASE(test_export_mjcf());
  RUN_CASE(test_v1());
  RUN_CASE(test_bad_input());
  RUN_CASE(test_numerical_failure());
  TEST_MAIN_END();
}
