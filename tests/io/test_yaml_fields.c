/* Tests of src/io/yaml_fields.c: the walker of field tables (types, required fields, bounds,
 * signs, ranges, choices, unknown keys named with the table's keys), and the files that
 * repeat the readers' tables: every key of a table (and every choice of an enum field) is in
 * the reader's fuzz dictionary (tests/fuzz/ *.dict) and in its document (docs/). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capture/capture_internal.h"
#include "io/environment_file.h"
#include "io/actuators_file.h"
#include "io/scenario_read.h"
#include "io/sensors_read.h"
#include "mission/mission_internal.h"
#include "study/study_internal.h"
#include "io/yaml_fields.h"
#include "testerror.h"
#include "testutil.h"

#define TMP "test_yaml_fields.tmp.yaml"

typedef struct demo {
  double mass, tol, gap, angle, pos[3], t;
  int steps, iters, flag, mode;
  char name[8];
} demo;

static const char *const modes[] = {"slow", "fast", NULL};
static const fmbi_field demo_fields[] = {
    FMB_STRING(demo, "name", name, FMB_FIELD_REQUIRED, "a name"),
    FMB_NUMBER(demo, "mass", mass, FMB_FIELD_POSITIVE, 1e12, "kg", "a mass"),
    FMB_NUMBER(demo, "tol", tol, FMB_FIELD_POSITIVE | FMB_FIELD_FINITE, 0, "", "a tolerance"),
    FMB_NUMBER(demo, "gap", gap, FMB_FIELD_NONNEG, 0, "m", "a gap"),
    FMB_RANGE(demo, "angle", angle, 0, -1, 2, "rad", "an angle"),
    FMB_VEC(demo, "pos", pos, 0, 3, 1e9, "m", "a position"),
    FMB_INT(demo, "steps", steps, 0, 1, 0, NULL, "a count"),
    FMB_INT(demo, "iters", iters, 0, 1, 50, "more does not help", "a capped count"),
    FMB_BOOL(demo, "flag", flag, 0, "a switch"),
    FMB_ENUM(demo, "mode", mode, 0, modes, "a choice"),
    FMB_SECTION("extra", "read by hand"),
    FMB_NUMBER(demo, "t", t, FMB_FIELD_POSITIVE | FMB_FIELD_SIGN_FIRST, 10, "s", "a time"),
    FMB_FIELDS_END};

/* Read text (a mapping) with demo_fields into *d; the status, err filled. */
static fmb_status read_demo(const char *text, demo *d, fmb_error *err) {
  FILE *fp = fopen(TMP, "w");
  CHECK(fp != NULL);
  if (!fp)
    return FMB_ERR_IO;
  fputs(text, fp);
  fclose(fp);
  fmbi_yaml y;
  struct fy_node *root;
  fmb_error_clear(err);
  fmb_status st = fmbi_yaml_open(&y, TMP, err, &root);
  if (st)
    return st;
  st = fmbi_fields_read(&y, root, 1, "demo", demo_fields, d);
  fmbi_yaml_close(&y);
  return st;
}

static void refused(const char *text, int line, const char *words) {
  demo d;
  fmb_error e;
  memset(&d, 0, sizeof d);
  CHECK(read_demo(text, &d, &e) == FMB_ERR_INPUT);
  check_error(&e, FMB_ERR_INPUT, TMP, line, words);
}

static void test_walker(void) {
  demo d;
  fmb_error e;
  memset(&d, 0, sizeof d);
  d.steps = 7; /* a default the walker leaves when the key is absent */
  CHECK(read_demo("name: arm\nmass: 2.5\ntol: 1e-9\ngap: 0\nangle: -1\npos: [1, 2, 3]\n"
                  "iters: 50\nflag: true\nmode: fast\nextra: {anything: [1]}\n",
                  &d, &e) == FMB_OK);
  CHECK(!strcmp(d.name, "arm"));
  CHECK(d.mass == 2.5 && d.tol == 1e-9 && d.gap == 0 && d.angle == -1);
  CHECK(d.pos[0] == 1 && d.pos[1] == 2 && d.pos[2] == 3);
  CHECK(d.steps == 7 && d.iters == 50 && d.flag == 1 && d.mode == 1);

  refused("mass: 1\n", 1, "missing required field 'name'");
  refused("name: a\nmass: 0\n", 2, "mass must be > 0, got 0");
  refused("name: a\nmass: 1e13\n", 2, "mass = 1e+13 is beyond its bound: |mass| <= 1e+12 kg");
  refused("name: a\nmass: x\n", 2, "mass must be a number, got 'x'");
  refused("name: a\ntol: -1\n", 2, "tol must be finite and > 0, got -1");
  refused("name: a\ngap: -0.5\n", 2, "gap must be >= 0, got -0.5");
  /* the bound before the sign, unless SIGN_FIRST */
  refused("name: a\nmass: -1e13\n", 2, "mass = -1e+13 is beyond its bound");
  refused("name: a\nt: -100\n", 2, "t must be > 0, got -100");
  refused("name: a\nt: 100\n", 2, "t = 100 is beyond its bound: |t| <= 10 s");
  refused("name: a\nangle: 3\n", 2, "angle = 3 is out of its range [-1, 2] rad (beyond it");
  refused("name: a\npos: [1, 2]\n", 2, "pos must have 3 values, found 2");
  refused("name: a\npos: [1, 2e9, 3]\n", 2, "pos[1] = 2e+09 is beyond its bound");
  refused("name: a\nsteps: 0\n", 2, "steps must be >= 1, got 0");
  refused("name: a\niters: 51\n", 2, "iters must be in [1, 50], got 51 (more does not help)");
  refused("name: a\nflag: 2\n", 2, "flag must be true or false, got '2'");
  refused("name: a\nmode: medium\n", 2, "mode must be one of slow, fast, got 'medium'");
  refused("name: toolongname\n", 1, "name is too long (at most 7 characters)");
  refused("name: a\nmas: 1\n", 2,
          "unknown field 'mas' (did you mean 'mass'? expected one of: name, mass, tol, gap, angle, "
          "pos, steps, iters, flag, mode, extra, t)");

  /* one field by key, required in this case though optional in the table */
  FILE *fp = fopen(TMP, "w");
  CHECK(fp != NULL);
  if (fp) {
    fputs("name: a\n", fp);
    fclose(fp);
  }
  fmbi_yaml y;
  struct fy_node *root;
  if (fmbi_yaml_open(&y, TMP, &e, &root) == FMB_OK) {
    CHECK(fmbi_fields_read_key(&y, root, 1, "demo", demo_fields, "mass", 0, &d) == FMB_OK);
    CHECK(fmbi_fields_read_key(&y, root, 1, "demo", demo_fields, "mass", FMB_FIELD_REQUIRED, &d) ==
          FMB_ERR_INPUT);
    check_error(&e, FMB_ERR_INPUT, TMP, 1, "missing required field 'mass'");
    fmbi_yaml_close(&y);
  } else {
    CHECK(0);
  }
  CHECK(fmbi_fields_find(demo_fields, "extra") == &demo_fields[10]);
  CHECK(fmbi_fields_find(demo_fields, "nothing") == NULL);
  CHECK(fmbi_fields_count(demo_fields) == 12);
  remove(TMP);
}

/* The whole file at path, NUL-terminated (NULL if it cannot be read). */
static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return NULL;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, fp) != (size_t)n)
    n = 0;
  if (s)
    s[n] = '\0';
  fclose(fp);
  return s;
}

/* word appears in text as a whole word (not inside a longer name). */
static int has_word(const char *text, const char *word) {
  size_t n = strlen(word);
  for (const char *p = text; (p = strstr(p, word)); p++) {
    int before = p == text || !(p[-1] == '_' || (p[-1] >= 'a' && p[-1] <= 'z'));
    int after = !(p[n] == '_' || (p[n] >= 'a' && p[n] <= 'z'));
    if (before && after)
      return 1;
  }
  return 0;
}

/* Every key of the tables (and every choice of their enum fields) as a "key" line of the
 * dictionary and a word of the document (or of its second, when there is one). */
static void check_tables(const char *name, const fmbi_field *const *tables, const char *dict,
                         const char *doc, const char *doc2) {
  char path[1024];
  snprintf(path, sizeof path, "%s/tests/fuzz/%s", FLEXMB_SOURCE_DIR, dict);
  char *d = slurp(path);
  snprintf(path, sizeof path, "%s/docs/%s", FLEXMB_SOURCE_DIR, doc);
  char *t = slurp(path), *t2 = NULL;
  if (doc2) {
    snprintf(path, sizeof path, "%s/docs/%s", FLEXMB_SOURCE_DIR, doc2);
    t2 = slurp(path);
    CHECK(t2 != NULL);
  }
  CHECK(d != NULL && t != NULL);
  for (int i = 0; d && t && tables[i]; i++)
    for (const fmbi_field *f = tables[i]; f->key; f++)
      for (int k = -1; k < 0 || (f->type == FMB_FIELD_ENUM && f->names[k]); k++) {
        const char *word = k < 0 ? f->key : f->names[k];
        char quoted[128];
        snprintf(quoted, sizeof quoted, "\n\"%s\"\n", word);
        if (!strstr(d, quoted)) {
          fprintf(stderr, "  %s: '%s' is missing from tests/fuzz/%s\n", name, word, dict);
          CHECK(0);
        }
        if (!has_word(t, word) && !(t2 && has_word(t2, word))) {
          fprintf(stderr, "  %s: '%s' is missing from docs/%s\n", name, word, doc);
          CHECK(0);
        }
      }
  free(d);
  free(t);
  free(t2);
}

#ifdef FLEXMB_TEST_FE
const fmbi_field *const *fe_structure_tables(void); /* src/fe/structure_file.c */
#endif

static void test_tables_documented(void) {
  check_tables("model", fmbi_model_tables(), "model.dict", "file_formats.md", NULL);
  check_tables("actuators", fmbi_actuators_tables(), "model.dict", "file_formats.md", "gnc.md");
  check_tables("modal", fmbi_modal_tables(), "modal.dict", "modal_format.md", NULL);
  check_tables("scenario", fmbi_scenario_tables(), "scenario.dict", "file_formats.md", NULL);
  check_tables("prescribed", fmbi_prescribed_tables(), "scenario.dict", "file_formats.md", NULL);
  check_tables("environment", fmbi_environment_tables(), "scenario.dict", "file_formats.md", NULL);
  check_tables("capture", fmbi_capture_tables(), "capture.dict", "file_formats.md", NULL);
  check_tables("study", fmbi_study_tables(), "study.dict", "file_formats.md", NULL);
#ifdef FLEXMB_TEST_FE
  check_tables("structure", fe_structure_tables(), "structure.dict", "file_formats.md",
               "fe_modal.md");
#endif
  check_tables("mission", fmbi_mission_tables(), "scenario.dict", "missions.md", NULL);
  check_tables("sensors", fmbi_sensors_tables(), "scenario.dict", "file_formats.md", "gnc.md");
}

/* The tables as markdown, one table per section (test_yaml_fields --markdown): the key tables
 * the documents hold, written from the readers' own. */
static void print_markdown(const char *name, const fmbi_field *const *tables) {
  static const char *const types[] = {"number", "vector", "integer", "true/false",
                                      "string", "choice", "section"};
  for (int i = 0; tables[i]; i++) {
    printf("\n%s, table %d\n\n| key | type | required | bounds | unit | meaning |\n"
           "|---|---|---|---|---|---|\n",
           name, i + 1);
    for (const fmbi_field *f = tables[i]; f->key; f++) {
      char bounds[64] = "";
      if (f->type == FMB_FIELD_INT || (f->flags & FMB_FIELD_RANGE))
        snprintf(bounds, sizeof bounds, f->hi > 0 ? "%g to %g" : ">= %g", f->lo, f->hi);
      else if (f->hi > 0)
        snprintf(bounds, sizeof bounds, "abs <= %g", f->hi);
      if (f->flags & (FMB_FIELD_POSITIVE | FMB_FIELD_NONNEG))
        snprintf(bounds + strlen(bounds), sizeof bounds - strlen(bounds), "%s%s",
                 bounds[0] ? ", " : "", f->flags & FMB_FIELD_POSITIVE ? "> 0" : ">= 0");
      printf("| `%s` | %s | %s | %s | %s | ", f->key, types[f->type],
             f->flags & FMB_FIELD_REQUIRED ? "yes" : "", bounds, f->unit ? f->unit : "");
      for (const char *c = f->doc ? f->doc : ""; *c; c++) /* a '|' would end the cell */
        fputs(*c == '|' ? "\\|" : (char[2]){*c, 0}, stdout);
      printf(" |\n");
    }
  }
}

int main(int argc, char **argv) {
  if (argc > 1 && !strcmp(argv[1], "--markdown")) {
    print_markdown("model", fmbi_model_tables());
    print_markdown("actuators", fmbi_actuators_tables());
    print_markdown("modal", fmbi_modal_tables());
    print_markdown("scenario", fmbi_scenario_tables());
    print_markdown("prescribed", fmbi_prescribed_tables());
    print_markdown("environment", fmbi_environment_tables());
    print_markdown("mission", fmbi_mission_tables());
    print_markdown("sensors", fmbi_sensors_tables());
    print_markdown("capture", fmbi_capture_tables());
    print_markdown("study", fmbi_study_tables());
#ifdef FLEXMB_TEST_FE
    print_markdown("structure", fe_structure_tables());
#endif
    return 0;
  }
  RUN_CASE(test_walker());
  RUN_CASE(test_tables_documented());
  TEST_MAIN_END();
}
