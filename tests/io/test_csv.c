/* Tests of src/io/csv.c: trimming fields, and reading a CSV file's text whole with a NUL byte
 * refused at its line and byte offset. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "testerror.h"
#include "testutil.h"

#define TMP "test_csv.tmp.csv"

static void write_bytes(const char *text, size_t len) {
  FILE *fp = fopen(TMP, "wb");
  CHECK(fp != NULL);
  if (!fp)
    return;
  CHECK(fwrite(text, 1, len, fp) == len);
  fclose(fp);
}

static void test_trim(void) {
  char a[] = "  \t x y \r\n", b[] = " \"t\" ", c[] = "\"", d[] = "";
  CHECK(!strcmp(fmbi_csv_trim(a), "x y"));
  CHECK(!strcmp(fmbi_csv_trim(b), "t"));
  CHECK(!strcmp(fmbi_csv_trim(c), "\""));
  CHECK(!strcmp(fmbi_csv_trim(d), ""));
}

static void test_read_text(void) {
  const char ok[] = "t,x\n0,1\r\n1,2";
  char *text;
  size_t len;
  fmb_error e;
  write_bytes(ok, sizeof ok - 1);
  CHECK(fmbi_csv_read_text(TMP, 1000, &text, &len, &e) == FMB_OK);
  CHECK(text && len == sizeof ok - 1 && !memcmp(text, ok, len) && text[len] == '\0');
  free(text);
  /* a NUL byte: a reader of C strings would drop "2,garbage" silently */
  const char nul[] = "t,x\n0,1\n1,2\0002,garbage\n";
  write_bytes(nul, sizeof nul - 1);
  CHECK(fmbi_csv_read_text(TMP, 1000, &text, &len, &e) == FMB_ERR_INPUT && !text && !len);
  check_error(&e, FMB_ERR_INPUT, TMP, 3, "NUL byte at byte offset 11 (column 4)");
  write_bytes("\0", 1);
  CHECK(fmbi_csv_read_text(TMP, 1000, &text, &len, &e) == FMB_ERR_INPUT);
  check_error(&e, FMB_ERR_INPUT, TMP, 1, "NUL byte at byte offset 0 (column 1)");
  /* the size bound, at and over it */
  write_bytes(ok, sizeof ok - 1);
  CHECK(fmbi_csv_read_text(TMP, sizeof ok - 1, &text, &len, &e) == FMB_OK);
  free(text);
  CHECK(fmbi_csv_read_text(TMP, sizeof ok - 2, &text, &len, &e) == FMB_ERR_INPUT && !text);
  check_error(&e, FMB_ERR_INPUT, TMP, 0, "is 12 bytes: more than the 11 bytes");
  /* an empty file is text; a missing one is not there */
  write_bytes("", 0);
  CHECK(fmbi_csv_read_text(TMP, 1000, &text, &len, &e) == FMB_OK && len == 0 && text[0] == '\0');
  free(text);
  remove(TMP);
  CHECK(fmbi_csv_read_text(TMP, 1000, &text, &len, &e) == FMB_ERR_IO && !text);
  check_error(&e, FMB_ERR_IO, TMP, 0, "cannot open file: No such file or directory");
}

int main(void) {
  RUN_CASE(test_trim());
  RUN_CASE(test_read_text());
  remove(TMP);
  TEST_MAIN_END();
}
