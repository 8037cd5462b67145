/* What a file is (fmb_file_kind, src/io/file_kind.c) and a scenario file run as it is
 * (fmb_run_file, src/study/run_file.c): each shipped format recognized, a file of another or
 * of no format, a missing file and a FIFO (never blocking) left to the loaders; a plain run and
 * a capture dispatched by their format with the overrides applied, an override naming no
 * field refused before anything runs; the two steps (fmb_run_file_load, fmb_run_file_exec):
 * what a load holds before the run, a mission's plan read by the run, a command's kind
 * forced, the run's figures and the overrides in its summary. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flexmb/study.h"
#include "testutil.h"

static char dir[256];

static const char *at(const char *name) {
  static char p[4][512];
  static int k;
  k = (k + 1) % 4;
  snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
  return p[k];
}

static const char *shipped(const char *rel) {
  static char p[4][1024];
  static int k;
  k = (k + 1) % 4;
  snprintf(p[k], sizeof p[k], "%s/models/%s", FLEXMB_SOURCE_DIR, rel);
  return p[k];
}

static void write_text(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  if (fp) {
    fputs(text, fp);
    fclose(fp);
  }
}

/* Rows of a CSV after its header, -1 if unreadable. */
static int csv_rows(const char *path) {
  FILE *fp = fopen(path, "r");
  if (!fp)
    return -1;
  int n = -1, c, last = '\n';
  while ((c = fgetc(fp)) != EOF) {
    if (c == '\n')
      n++;
    last = c;
  }
  fclose(fp);
  return last == '\n' ? n : n + 1;
}

static void test_kinds(void) {
  fmb_file_info info;
  CHECK(fmb_file_kind(shipped("krb_beam.yaml"), &info) == FMB_FILE_MODEL);
  CHECK(!strcmp(info.format, "flexmb-model") && info.format_line > 0);
  CHECK(fmb_file_kind(shipped("scenarios/V1.yaml"), &info) == FMB_FILE_SCENARIO);
  CHECK(info.model[0] && info.model_line > 0); /* a scenario's model: line too */
  CHECK(fmb_file_kind(shipped("scenarios/capture.yaml"), &info) == FMB_FILE_CAPTURE);
  CHECK(fmb_file_kind(shipped("beams/krb_beam.fmbmodal.yaml"), &info) == FMB_FILE_MODAL);
  CHECK(fmb_file_kind(shipped("studies/berthing_safe_time.yaml"), &info) == FMB_FILE_STUDY);
  write_text(at("other.yaml"), "# a comment\nformat: 'something-else'  # not ours\n");
  CHECK(fmb_file_kind(at("other.yaml"), &info) == FMB_FILE_OTHER);
  CHECK(!strcmp(info.format, "something-else") && info.format_line == 2);
  write_text(at("none.yaml"), "bodies: []\n  format: flexmb-model\n"); /* not at the top */
  CHECK(fmb_file_kind(at("none.yaml"), &info) == FMB_FILE_UNKNOWN);
  CHECK(fmb_file_kind(at("missing.yaml"), &info) == FMB_FILE_UNKNOWN);
  CHECK(fmb_file_kind(NULL, &info) == FMB_FILE_UNKNOWN);
  CHECK(mkfifo(at("fifo"), 0600) == 0);
  alarm(10); /* a FIFO without a writer: refused unread, never waited on */
  CHECK(fmb_file_kind(at("fifo"), &info) == FMB_FILE_UNKNOWN);
  alarm(0);
  CHECK(!strcmp(fmb_file_format_name(FMB_FILE_CAPTURE), "flexmb-capture"));
  CHECK(!strcmp(fmb_file_format_what(FMB_FILE_STUDY), "a study file"));
  CHECK(!strcmp(fmb_file_format_name(FMB_FILE_OTHER), "") &&
        !strcmp(fmb_file_format_what(FMB_FILE_UNKNOWN), ""));
}

/* path run with the overrides sets[0..n-1]: its status, *ran and the CSV's rows. */
static fmb_status run(const char *path, const char *const *sets, int n, const char *csv,
                      const char **ran, fmb_error *err) {
  fmb_overrides *o = fmb_overrides_new();
  for (int i = 0; o && i < n; i++)
    CHECK(fmb_overrides_add(o, sets[i], err) == FMB_OK);
  fmb_status st = fmb_run_file(path, NULL, o, csv, ran, err);
  fmb_overrides_free(o);
  return st;
}

static void test_runs(void) {
  fmb_error err;
  const char *ran = NULL;
  const char *plain[] = {"t_final=0.1"};
  CHECK(run(shipped("scenarios/V1.yaml"), plain, 1, at("v1.csv"), &ran, &err) == FMB_OK);
  CHECK(ran && !strcmp(ran, "run"));
  CHECK(csv_rows(at("v1.csv")) == 11); /* t = 0, 0.01, ..., 0.1 */
  CHECK(access(at("v1.summary.json"), F_OK) == 0);

  const char *capture[] = {"t_final=0.02"};
  CHECK(run(shipped("scenarios/capture.yaml"), capture, 1, at("cap.csv"), &ran, &err) == FMB_OK);
  CHECK(ran && !strcmp(ran, "capture"));
  CHECK(csv_rows(at("cap.csv")) > 1);

  const char *unused[] = {"t_final=0.1", "no_such_field=1"};
  CHECK(run(shipped("scenarios/V1.yaml"), unused, 2, at("bad.csv"), &ran, &err) == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "no_such_field") != NULL); /* the loader judges it as a written field */
  CHECK(ran && !strcmp(ran, "") && access(at("bad.csv"), F_OK) != 0);

  CHECK(run(at("missing.yaml"), NULL, 0, at("m.csv"), &ran, &err) != FMB_OK);
  CHECK(ran && !strcmp(ran, ""));
}

/* 1 when the file at path holds text. */
static int file_has(const char *path, const char *text) {
  FILE *fp = fopen(path, "r");
  char buf[65536];
  size_t n = fp ? fread(buf, 1, sizeof buf - 1, fp) : 0;
  if (fp)
    fclose(fp);
  buf[n] = '\0';
  return strstr(buf, text) != NULL;
}

static fmb_loaded_run *load(const char *path, fmb_file_format as, const char *set,
                            fmb_overrides **o, fmb_error *err) {
  fmb_load_options lo;
  fmb_load_options_default(&lo);
  *o = fmb_overrides_new();
  if (set)
    CHECK(fmb_overrides_add(*o, set, err) == FMB_OK);
  lo.overrides = *o;
  return fmb_run_file_load(path, as, &lo, err);
}

static void test_steps(void) {
  fmb_error err;
  fmb_overrides *o;
  fmb_loaded_run *lr =
      load(shipped("scenarios/V1.yaml"), FMB_FILE_UNKNOWN, "t_final=0.1", &o, &err);
  CHECK(lr && lr->kind == FMB_FILE_SCENARIO && !strcmp(lr->what, "run"));
  if (lr) {
    CHECK(lr->scenario && !lr->capture && !lr->mission && !lr->mission_summary);
    CHECK(lr->report && lr->report->rows == 0);        /* nothing run yet */
    CHECK(lr->n_warnings == lr->scenario->n_warnings); /* the scenario's doubts */
    CHECK(fmb_run_file_exec(lr, NULL, at("s.csv"), &err) == FMB_OK);
    CHECK(lr->report->rows == 11 && lr->report->completed);
    CHECK(csv_rows(at("s.csv")) == 11);
    CHECK(file_has(at("s.summary.json"), "\"overrides\": {\"t_final\": \"0.1\"}"));
  }
  fmb_loaded_run_free(lr);
  fmb_overrides_free(o);

  /* a mission: its plan read by the run, with the load's overrides */
  lr = load(shipped("scenarios/berthing_fast.yaml"), FMB_FILE_UNKNOWN, "t_final=0.2", &o, &err);
  fmb_overrides_free(o); /* the scenario keeps what it was read with */
  CHECK(lr && !strcmp(lr->what, "mission") && lr->mission_summary && !lr->mission);
  if (lr) {
    CHECK(fmb_run_file_exec(lr, NULL, NULL, &err) == FMB_OK);
    CHECK(lr->mission && lr->report == &lr->mission_summary->run);
    CHECK_NEAR(lr->report->t_end, 0.2, 1e-12);
  }
  fmb_loaded_run_free(lr);

  /* a capture: by its format, or refused by the scenario loader when a command forces it */
  lr = load(shipped("scenarios/capture.yaml"), FMB_FILE_UNKNOWN, "t_final=0.02", &o, &err);
  CHECK(lr && lr->kind == FMB_FILE_CAPTURE && !strcmp(lr->what, "capture") && lr->capture);
  if (lr) {
    CHECK(lr->report == &lr->capture_report->run);
    CHECK(fmb_run_file_exec(lr, NULL, NULL, &err) == FMB_OK);
    CHECK(lr->report->steps > 0);
  }
  fmb_loaded_run_free(lr);
  fmb_overrides_free(o);
  lr = load(shipped("scenarios/capture.yaml"), FMB_FILE_SCENARIO, NULL, &o, &err);
  CHECK(lr == NULL && err.status == FMB_ERR_INPUT); /* the scenario loader judges it */
  fmb_overrides_free(o);
  lr = load(shipped("scenarios/V1.yaml"), FMB_FILE_CAPTURE, NULL, &o, &err);
  CHECK(lr == NULL && err.status == FMB_ERR_INPUT);
  fmb_overrides_free(o);

  /* an override that went into no file: no loaded run */
  lr = load(shipped("scenarios/V1.yaml"), FMB_FILE_UNKNOWN, "model.no_such.x=1", &o, &err);
  CHECK(lr == NULL && err.status == FMB_ERR_INPUT);
  fmb_overrides_free(o);
}

int main(void) {
  snprintf(dir, sizeof dir, "%s/flexmb-run-file-XXXXXX",
           getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
  if (!mkdtemp(dir))
    return 1;
  RUN_CASE(test_kinds());
  RUN_CASE(test_runs());
  RUN_CASE(test_steps());
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0)
    fprintf(stderr, "could not remove %s\n", dir);
  TEST_MAIN_END();
}
