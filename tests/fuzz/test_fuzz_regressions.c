/* The inputs the fuzzers (tests/fuzz, tools/fuzz.sh) found that crashed, hung or leaked a
 * reader, kept in tests/data/fuzz/: each is put where its harness puts its input (the work
 * tree of fuzz_common.h, beside copies of the shipped models) and read by the same reader,
 * which must now fail cleanly: FMB_ERR_INPUT naming the file, the line and what is wrong. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/capture.h"
#include "flexmb/compare.h"
#include "flexmb/files.h"
#include "flexmb/mission.h"
#include "fuzz_common.h"
#include "testerror.h"
#include "testutil.h"

typedef enum { MODEL, SCENARIO, MISSION, CAPTURE, MODAL, TRACE, TABLE, URDF } reader;

/* Put the input in place and read it: the reader's status, err filled. */
static fmb_status load(reader r, const char *data_file, fmb_error *err) {
  char in[FMB_PATH_MAX], path[FMB_PATH_MAX];
  snprintf(in, sizeof in, "%s/fuzz/%s", FLEXMB_TEST_DATA, data_file);
  FILE *fp = fopen(in, "rb");
  CHECK(fp != NULL);
  if (!fp)
    return FMB_OK;
  static unsigned char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf, fp);
  fclose(fp);
  static const char *const rel[] = {FUZZ_MODEL, FUZZ_SCENARIO, FUZZ_SCENARIO, FUZZ_CAPTURE,
                                    FUZZ_MODAL, FUZZ_TRACE,    FUZZ_TABLE,    FUZZ_URDF};
  fuzz_write(rel[r], buf, n, path);
  fmb_error_clear(err);
  void *obj = NULL;
  switch (r) {
  case MODEL:
    fmb_model_free(obj = fmb_model_load(path, err));
    break;
  case SCENARIO:
    fmb_scenario_free(obj = fmb_scenario_load(path, err));
    break;
  case MISSION: {
    fmb_scenario *sc = fmb_scenario_load(path, err);
    CHECK(sc != NULL); /* the scenario part is good, its mission: section not */
    fmb_mission ms;
    fmb_status st = sc ? fmb_mission_load(sc, &ms, err) : FMB_OK;
    fmb_scenario_free(sc);
    return st;
  }
  case CAPTURE:
    fmb_capture_scenario_free(obj = fmb_capture_scenario_load(path, err));
    break;
  case MODAL:
    fmb_modal_free(obj = fmb_modal_load(path, NULL, err));
    break;
  case TRACE:
    fmb_trace_free(obj = fmb_trace_load(path, err));
    break;
  case URDF:
    fuzz_write(FUZZ_URDF_MODEL, (const unsigned char *)fuzz_urdf_model, strlen(fuzz_urdf_model),
               path);
    fmb_model_free(obj = fmb_model_load(path, err));
    break;
  case TABLE:
    fuzz_write(FUZZ_TABLE_SCENARIO, (const unsigned char *)fuzz_table_scenario,
               strlen(fuzz_table_scenario), path);
    fmb_scenario_free(obj = fmb_scenario_load(path, err));
    break;
  }
  return obj ? FMB_OK : err->status;
}

/* data_file, read by r, fails at line of file (the harness's name for it) with words. */
static void fails(reader r, const char *data_file, const char *file, int line, const char *words) {
  fmb_error e;
  fmb_status st = load(r, data_file, &e);
  CHECK(st == FMB_ERR_INPUT);
  if (st == FMB_ERR_INPUT || st != FMB_OK)
    check_error(&e, FMB_ERR_INPUT, file, line, words);
  else
    fprintf(stderr, "  %s was read without an error\n", data_file);
}

/* '%', 0xff, newline: libfyaml 0.7.12 loops forever in fy_scan_directive (a directive whose
 * name holds a byte that is not UTF-8); refused by yaml_read.c before the library sees it. */
static void test_yaml_directive_not_utf8(void) {
  const char *f = "yaml-directive-not-utf8.yaml",
             *w = "not valid UTF-8: byte 0xff at byte offset 1";
  fails(MODEL, f, FUZZ_MODEL, 1, w);
  fails(SCENARIO, f, FUZZ_SCENARIO, 1, w);
  fails(CAPTURE, f, FUZZ_CAPTURE, 1, w);
  fails(MODAL, f, FUZZ_MODAL, 1, w);
}

/* An explicit key ('?' beginning a line): libfyaml 0.7.12 segfaults in
 * fy_indent_vacuum_internal on "? t:<tab>?" and "? ::<tab>:", and leaks on "? " and twelve
 * quotes (the structure, study and capture harnesses); refused by yaml_read.c, at any depth. */
static void test_yaml_explicit_key(void) {
  const char *w = "begins with the explicit-key indicator '?'";
  fails(MODEL, "yaml-explicit-key-crash.yaml", FUZZ_MODEL, 1, w);
  fails(SCENARIO, "yaml-explicit-key-crash2.yaml", FUZZ_SCENARIO, 1, w);
  fails(CAPTURE, "yaml-explicit-key-leak.yaml", FUZZ_CAPTURE, 1, w);
  fails(MODEL, "yaml-explicit-key-nested.yaml", FUZZ_MODEL, 4, w);
  /* the same crash with the '?' after a key's ':' or a sequence's '-' on the line */
  const char *v = "holds the explicit-key indicator '?'";
  fails(CAPTURE, "yaml-explicit-key-value-crash.yaml", FUZZ_CAPTURE, 2, v);
  fails(MODAL, "yaml-explicit-key-seq-crash.yaml", FUZZ_MODAL, 1, v);
}

/* The same hang as the fuzzers found it, within seconds, before yaml_read.c checked the text:
 * '%' and 0xff 0xff 0xff 0x13 (model harness), and a shipped scenario whose first line became
 * '%# Target berthi...' with 0xc2 0xff... further on (scenario harness). */
static void test_fuzzer_hangs(void) {
  fails(MODEL, "model-hang-directive.yaml", FUZZ_MODEL, 1,
        "not valid UTF-8: byte 0xff at byte offset 1 (column 2)");
  fails(SCENARIO, "scenario-hang-directive.yaml", FUZZ_SCENARIO, 1,
        "not valid UTF-8: byte 0xc2 at byte offset 49 (column 50)");
}

/* Numbers too large for the int they were converted to (UB; clang's float-cast-overflow):
 * found by review, reproduced by the capture and scenario harnesses. */
static void test_float_to_int(void) {
  fails(CAPTURE, "capture-output-every-huge.yaml", FUZZ_CAPTURE, 7,
        "output_every must be an integer, got '1e300'");
  fails(MISSION, "mission-ik-max-iterations-huge.yaml", FUZZ_SCENARIO, 17,
        "max_iterations must be an integer, got '1e300'");
}

/* Entities in a URDF's document type (review, and the URDF harness's seeds): an external one
 * is never loaded, a declaration is refused (urdf_read.c); libxml2 itself stops the billion
 * laughs (nested entities, 10^9 "lol") as a loop before flexmb sees the tree. */
static void test_urdf_entities(void) {
  fails(URDF, "urdf-external-entity.urdf", FUZZ_URDF, 3, "the document type declares entities");
  fails(URDF, "urdf-billion-laughs.urdf", FUZZ_URDF, 15, "Detected an entity reference loop");
  /* an unterminated entity declaration: the SAX pass counting the links (no tree builder) left
   * the document type libxml2 made for it unfreed (the URDF fuzzer; LeakSanitizer) */
  fails(URDF, "urdf-doctype-count-pass.urdf", FUZZ_URDF, 3,
        "malformed XML: xmlParseEntityDecl: entity a0 not terminated");
}

int main(void) {
  RUN_CASE(test_yaml_directive_not_utf8());
  RUN_CASE(test_fuzzer_hangs());
  RUN_CASE(test_yaml_explicit_key());
  RUN_CASE(test_float_to_int());
  RUN_CASE(test_urdf_entities());
  TEST_MAIN_END();
}
