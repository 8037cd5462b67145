/* The library's sweep without a run function (fmb_study_exec.run NULL: a fork and exec of the
 * flexmb executable per case, what a client of the library gets) against `flexmb sweep` (kept
 * workers running `flexmb run` in themselves): the same rows, wall times aside, and each ok
 * case's CSV the same bytes; an ok, a diverging and a bad-input case in their rows. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexmb/study.h"
#include "testutil.h"

/* The whole text of a file (malloc'd; NULL if unreadable). */
static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return NULL;
  char *buf = malloc(1 << 22);
  size_t n = buf ? fread(buf, 1, (1 << 22) - 1, fp) : 0;
  fclose(fp);
  if (buf)
    buf[n] = '\0';
  return buf;
}

/* Field k of a CSV line (the fields before the last one hold no commas) into buf. */
static void field(const char *line, int k, char *buf, size_t n) {
  const char *p = line;
  for (int c = 0; c < k; c++) {
    p += strcspn(p, ",\n");
    if (*p != ',') {
      buf[0] = '\0';
      return;
    }
    p++;
  }
  snprintf(buf, n, "%.*s", (int)strcspn(p, ",\n"), p);
}

/* Two summary.csv texts equal line by line in every field but the wall_s column's. */
static int same_but_wall(const char *a, const char *b) {
  int wall = -1, nf = 1;
  for (const char *p = a; *p && *p != '\n'; p++)
    nf += *p == ',';
  for (int k = 0; k < nf; k++) {
    char name[64];
    field(a, k, name, sizeof name);
    if (!strcmp(name, "wall_s"))
      wall = k;
  }
  while (*a && *b) {
    for (int k = 0; k < nf - 1; k++) { /* the last field (message) compared whole below */
      char fa[2048], fb[2048];
      field(a, k, fa, sizeof fa), field(b, k, fb, sizeof fb);
      if (k != wall && strcmp(fa, fb))
        return 0;
    }
    const char *ea = strchr(a, '\n'), *eb = strchr(b, '\n');
    const char *la = a, *lb = b;
    for (int k = 0; k < nf - 1 && la && lb; k++) /* the message: the rest of the line */
      la = strchr(la, ','), lb = strchr(lb, ','), la = la ? la + 1 : NULL, lb = lb ? lb + 1 : NULL;
    if (!ea || !eb || !la || !lb || ea - la != eb - lb || strncmp(la, lb, (size_t)(ea - la)))
      return 0;
    a = ea + 1, b = eb + 1;
  }
  return *a == *b;
}

static void test_exec_equals_workers(void) {
  char dir[] = "/tmp/flexmb_study_exec.XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  char study[256], a[256], b[256], cmd[1024];
  snprintf(study, sizeof study, "%s/study.yaml", dir);
  snprintf(a, sizeof a, "%s/exec", dir);
  snprintf(b, sizeof b, "%s/workers", dir);
  FILE *fp = fopen(study, "w");
  CHECK(fp != NULL);
  fprintf(fp,
          "format: flexmb-study\nversion: 1\nscenario: %s/models/scenarios/berthing_fast.yaml\n"
          "set: {t_final: 2}\nkeep: csv\ngrid:\n  mission.plan.duration: [4, 0.02]\n"
          "  mission.plan.profile: [cubic, quartic]\n",
          FLEXMB_SOURCE_DIR);
  fclose(fp);
  fmb_error err;
  fmb_study *st = fmb_study_load(study, &err);
  CHECK(st != NULL && st->n_cases == 4);
  fmb_study_exec ex = {FLEXMB_CLI, a, 2, 0, 0, 1, 0, 1, NULL, NULL, 0, NULL};
  int failed = -1;
  CHECK(st && fmb_study_run(st, &ex, 1, &failed, &err) == FMB_OK);
  CHECK(failed == 3);
  snprintf(cmd, sizeof cmd, "%s sweep %s -o %s -j 2 -q 2>/dev/null", FLEXMB_CLI, study, b);
  CHECK(system(cmd) != -1);
  char pa[300], pb[300];
  snprintf(pa, sizeof pa, "%s/summary.csv", a);
  snprintf(pb, sizeof pb, "%s/summary.csv", b);
  char *ta = slurp(pa), *tb = slurp(pb);
  CHECK(ta && tb);
  if (ta && tb) {
    CHECK(strstr(ta, "\nc0000,ok,4,cubic,") && strstr(ta, "\nc0001,bad input,4,quartic,"));
    CHECK(strstr(ta, "\nc0002,numerical failure,0.02,cubic,") &&
          strstr(ta, "\nc0003,bad input,0.02,quartic,"));
    CHECK(same_but_wall(ta, tb));
  }
  free(ta), free(tb);
  snprintf(pa, sizeof pa, "%s/cases/c0000/out.csv", a);
  snprintf(pb, sizeof pb, "%s/cases/c0000/out.csv", b);
  ta = slurp(pa), tb = slurp(pb);
  CHECK(ta && tb && strlen(ta) > 1000 && strcmp(ta, tb) == 0);
  free(ta), free(tb);
  fmb_study_free(st);
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  CHECK(system(cmd) == 0);
}

int main(void) {
  RUN_CASE(test_exec_equals_workers());
  TEST_MAIN_END();
}
