/* Tests of src/io/yaml_read.c: the check of the text before libfyaml parses it (UTF-8, the
 * characters YAML allows, the size), with the line and byte offset of the offending byte, on
 * the path and the in-memory entry points; and texts that pass it still parse as before. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/yaml_read.h"
#include "testerror.h"
#include "testutil.h"

#define TMP "test_yaml_read.tmp.yaml"

static void write_bytes(const char *text, size_t len) {
  FILE *fp = fopen(TMP, "wb");
  CHECK(fp != NULL);
  if (!fp)
    return;
  CHECK(fwrite(text, 1, len, fp) == len);
  fclose(fp);
}

/* Open the bytes through the path (fmbi_yaml_open) and, when text is 1, from memory
 * (fmbi_yaml_open_text); returns the status of the path's, err filled. */
static fmb_status open_bytes(const char *text, size_t len, int in_memory, fmb_error *err) {
  fmbi_yaml y;
  struct fy_node *root;
  fmb_status st;
  fmb_error_clear(err);
  if (in_memory) {
    char *copy = malloc(len + 1);
    CHECK(copy != NULL);
    memcpy(copy, text, len);
    copy[len] = '\0';
    st = fmbi_yaml_open_text(&y, TMP, copy, len, err, &root);
  } else {
    write_bytes(text, len);
    st = fmbi_yaml_open(&y, TMP, err, &root);
  }
  if (!st)
    fmbi_yaml_close(&y);
  return st;
}

/* The bytes are refused on both paths with that line and these words in the message. */
static void refused(const char *text, size_t len, int line, const char *words) {
  for (int mem = 0; mem < 2; mem++) {
    fmb_error e;
    CHECK(open_bytes(text, len, mem, &e) == FMB_ERR_INPUT);
    check_error(&e, FMB_ERR_INPUT, TMP, line, words);
  }
}

static void accepted(const char *text) {
  for (int mem = 0; mem < 2; mem++) {
    fmb_error e;
    char buf[2048];
    fmb_status st = open_bytes(text, strlen(text), mem, &e);
    CHECK(st == FMB_OK);
    if (st)
      fprintf(stderr, "  refused %s: %s\n", text, fmb_error_format(&e, buf, sizeof buf));
  }
}

#define REFUSED(lit, line, words) refused(lit, sizeof lit - 1, line, words)

static void test_libfyaml_hang(void) {
  /* libfyaml 0.7.12 loops forever on these (a directive with a byte that is not UTF-8) */
  REFUSED("%\xff\n", 1, "byte 0xff at byte offset 1 (column 2)");
  REFUSED("%\xff", 1, "byte offset 1");
  REFUSED("a: 1\n%\x80\n", 2, "byte 0x80 at byte offset 6 (column 2)");
  REFUSED("%TAG\xfe\n", 1, "byte 0xfe at byte offset 4");
}

static void test_utf8(void) {
  accepted("name: \"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9b\xb0\"\nvalue: 1\n"); /* 2, 3, 4 bytes */
  accepted("\xef\xbb\xbfname: x\n");                                           /* a BOM */
  accepted("a: 1\r\nb: \"\xc2\x85\xc2\xa0\"\r\n");                             /* NEL, NBSP, CRLF */
  /* what libfyaml takes silently in a plain scalar */
  REFUSED("a: \xff\n", 1, "not valid UTF-8: byte 0xff at byte offset 3 (column 4)");
  REFUSED("a: 1\nb: \xc3\n", 2, "byte 0xc3 at byte offset 8"); /* truncated at the line end */
  REFUSED("a: \xc3", 1, "byte 0xc3 at byte offset 3");         /* truncated at the end */
  REFUSED("a: \xc0\xaf\n", 1, "byte 0xc0");                    /* overlong '/' */
  REFUSED("a: \xe0\x80\xaf\n", 1, "byte 0xe0");                /* overlong, 3 bytes */
  REFUSED("a: \xed\xa0\x80\n", 1, "byte 0xed");                /* a surrogate, U+D800 */
  REFUSED("a: \xf4\x90\x80\x80\n", 1, "byte 0xf4");            /* above U+10FFFF */
  REFUSED("a: \xf5\x80\x80\x80\n", 1, "byte 0xf5");
  REFUSED("a: \xe2\x82x\n", 1, "byte 0xe2 at byte offset 3"); /* a continuation missing */
}

static void test_characters(void) {
  REFUSED("a: 1\nb: 2\x00\n", 2, "NUL byte at byte offset 9 (column 5)");
  REFUSED("\x00", 1, "NUL byte at byte offset 0");
  REFUSED("a: 1\n\x01: 2\n", 2, "U+0001 at byte offset 5 (column 1)");
  REFUSED("a: \"x\x1by\"\n", 1, "U+001B");
  REFUSED("a: x\x7f\n", 1, "U+007F");
  REFUSED("a: \xc2\x9b\n", 1, "U+009B");     /* a C1 control */
  REFUSED("a: \xef\xbf\xbe\n", 1, "U+FFFE"); /* a non-character */
  /* a lone CR ends a line as YAML says; the line after it is line 2 */
  REFUSED("a: 1\rb: \x02\n", 2, "U+0002 at byte offset 8 (column 4)");
  REFUSED("a: 1\r\nb: \x02\n", 2, "U+0002 at byte offset 9 (column 4)");
  accepted("a: \"tab\there\"\n");
}

static void test_size(void) {
  /* one byte over the bound, sparse: the file is refused before it is parsed */
  FILE *fp = fopen(TMP, "wb");
  CHECK(fp != NULL);
  if (!fp)
    return;
  CHECK(fseek(fp, FMB_YAML_MAX_BYTES, SEEK_SET) == 0);
  CHECK(fputc('\n', fp) == '\n');
  fclose(fp);
  fmbi_yaml y;
  struct fy_node *root;
  fmb_error e;
  CHECK(fmbi_yaml_open(&y, TMP, &e, &root) == FMB_ERR_INPUT);
  check_error(&e, FMB_ERR_INPUT, TMP, 0, "more than the 256 MiB");
  remove(TMP);
}

static void test_messages(void) {
  /* what was there before the check is unchanged: a missing file, a syntax error's line */
  fmbi_yaml y;
  struct fy_node *root;
  fmb_error e;
  remove(TMP);
  CHECK(fmbi_yaml_open(&y, TMP, &e, &root) == FMB_ERR_IO);
  check_error(&e, FMB_ERR_IO, TMP, 0, "cannot open file: No such file or directory");
  REFUSED("a: 1\nb: c: d\n", 2, "YAML syntax error");
  REFUSED("- 1\n- 2\n", 1, "must be a mapping");
  REFUSED("", 0, "holds no YAML document");
}

int main(void) {
  RUN_CASE(test_libfyaml_hang());
  RUN_CASE(test_utf8());
  RUN_CASE(test_characters());
  RUN_CASE(test_size());
  RUN_CASE(test_messages());
  remove(TMP);
  TEST_MAIN_END();
}
