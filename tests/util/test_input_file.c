/* src/util/input_file.c: a regular file is read whole, at and below its limit; over the limit
 * (a sparse file: refused from its size, unread) it is refused with its size; a FIFO without a
 * writer is refused at once (the open does not wait), as is a character device node made here
 * (when this process may make one); a directory and a missing file are I/O errors with errno's
 * text; a record relocated keeps its status, message and errno. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "testutil.h"
#include "util/input_file.h"

static const char *dir = "test_input_file.tmp";

static void path_of(char *buf, size_t n, const char *name) {
  snprintf(buf, n, "%s/%s", dir, name);
}

static void regular(void) {
  char p[256];
  path_of(p, sizeof p, "a.txt");
  FILE *fp = fopen(p, "wb");
  CHECK(fp != NULL);
  if (!fp)
    return;
  fputs("t,x\n0,1\n", fp), fclose(fp);
  char *text = NULL;
  size_t len = 0;
  fmb_error e;
  CHECK(fmbi_input_read(p, 8, NULL, &text, &len, &e) == FMB_OK && len == 8 &&
        !strcmp(text, "t,x\n0,1\n"));
  free(text);
  CHECK(fmbi_input_read(p, 7, "the table", &text, &len, &e) == FMB_ERR_INPUT && !text && !len);
  CHECK(!strcmp(e.file, p) && e.line == 0 &&
        !strcmp(e.msg, "the table is 8 bytes: more than the 7 bytes flexmb reads from a file of "
                       "its kind"));
  CHECK(fmbi_input_check(p, 8, NULL, &e) == FMB_OK);
  fp = fmb_input_fopen(p, 8, NULL, &e);
  CHECK(fp != NULL && fgetc(fp) == 't');
  if (fp)
    fclose(fp);
}

static void sparse(void) {
  char p[256];
  path_of(p, sizeof p, "big.yaml");
  int fd = open(p, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  CHECK(fd >= 0 && ftruncate(fd, (off_t)1 << 30) == 0);
  close(fd);
  char *text = NULL;
  size_t len = 0;
  fmb_error e;
  CHECK(fmbi_input_read(p, FMB_INPUT_MAX_YAML, NULL, &text, &len, &e) == FMB_ERR_INPUT && !text);
  char want[512];
  snprintf(want, sizeof want,
           "'%s' is 1073741824 bytes (1 GiB): more than the 256 MiB flexmb reads from a file of "
           "its kind",
           p);
  CHECK(!strcmp(e.msg, want));
  remove(p);
}

static void not_regular(void) {
  char p[256];
  path_of(p, sizeof p, "fifo");
  CHECK(mkfifo(p, 0600) == 0);
  fmb_error e;
  CHECK(fmbi_input_open(p, 100, NULL, &e) == -1 && e.status == FMB_ERR_INPUT);
  CHECK(strstr(e.msg, "is a FIFO (named pipe), not a regular file") != NULL);
  CHECK(fmb_input_fopen(p, 100, "the table 'fifo'", &e) == NULL &&
        !strncmp(e.msg, "the table 'fifo' is a FIFO", 26));
  path_of(p, sizeof p, "zero");
  if (mknod(p, S_IFCHR | 0600, makedev(1, 5)) == 0) {
    CHECK(fmbi_input_check(p, 100, NULL, &e) == FMB_ERR_INPUT);
    CHECK(strstr(e.msg, "is a character device, not a regular file") != NULL);
  } else {
    fprintf(stderr, "  no character device made here (%s): that case left out\n", strerror(errno));
  }
}

static void io_errors(void) {
  fmb_error e;
  char *text = NULL;
  size_t len = 0;
  CHECK(fmbi_input_read(dir, 100, NULL, &text, &len, &e) == FMB_ERR_IO && e.errnum == EISDIR);
  CHECK(!strcmp(e.msg, "cannot read it: Is a directory") && !strcmp(e.file, dir));
  char p[256];
  path_of(p, sizeof p, "missing.csv");
  CHECK(fmb_input_fopen(p, 100, "the CSV file", &e) == NULL && e.status == FMB_ERR_IO);
  CHECK(!strcmp(e.msg, "cannot open the CSV file: No such file or directory") &&
        e.errnum == ENOENT);
  /* located where another file names it */
  CHECK(fmbi_input_locate(&e, "s.yaml", 7, "model") == FMB_ERR_IO);
  CHECK(!strcmp(e.file, "s.yaml") && e.line == 7 && !strcmp(e.where, "model") &&
        e.errnum == ENOENT && strstr(e.msg, "No such file") != NULL);
}

int main(void) {
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", dir, dir);
  CHECK(system(cmd) == 0);
  RUN_CASE(regular());
  RUN_CASE(sparse());
  RUN_CASE(not_regular());
  RUN_CASE(io_errors());
  TEST_MAIN_END();
}
