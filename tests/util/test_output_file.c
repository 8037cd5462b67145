/* src/util/output_file.c: targets that are not regular files (a device node made by mknod, a
 * FIFO, a symbolic link, a directory) are refused and left as they were; an input named
 * through a hard link or another path is found by device and inode; a file is written beside
 * its target and renamed only onto a regular file or nothing; a stale result is removed only
 * when it is a regular file; two outputs of one command are two files; a file being written
 * is locked against a second writer. Everything happens in a fresh temporary folder. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include "testutil.h"
#include "util/output_file.h"

static char dir[256];

static const char *at(const char *name) {
  static char buf[4][512];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

static void put(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  fputs(text, fp);
  fclose(fp);
}

static int holds(const char *path, const char *text) {
  char buf[256] = {0};
  FILE *fp = fopen(path, "r");
  if (!fp)
    return 0;
  size_t n = fread(buf, 1, sizeof buf - 1, fp);
  fclose(fp);
  return n == strlen(text) && !memcmp(buf, text, n);
}

static int refused(const char *path, const char *option, const char *phrase) {
  fmb_error err;
  fmb_status st = fmb_output_check(path, option, NULL, NULL, &err);
  return st == FMB_ERR_INPUT && strstr(err.msg, phrase) && !strcmp(err.where, option);
}

static void test_kinds(void) {
  CHECK(fmb_output_check(at("new.csv"), "-o", NULL, NULL, NULL) == FMB_OK);
  put(at("old.csv"), "old\n");
  CHECK(fmb_output_check(at("old.csv"), "-o", NULL, NULL, NULL) == FMB_OK);
  if (mknod(at("null"), S_IFCHR | 0666, makedev(1, 3)) == 0) {
    CHECK(refused(at("null"), "-o", "is a character device, not a regular file"));
    fmb_output o;
    fmb_error err;
    /* named as the temporary file too: opened neither for writing nor removed */
    CHECK(fmb_output_open(&o, at("x.csv"), at("null"), "-o", &err) == FMB_ERR_INPUT);
    CHECK(fmbi_output_remove_stale(at("null")) == 0);
    struct stat s;
    CHECK(lstat(at("null"), &s) == 0 && S_ISCHR(s.st_mode));
  } else {
    printf("mknod not permitted (%s): the device case is skipped\n", strerror(errno));
  }
  CHECK(mkfifo(at("fifo"), 0666) == 0);
  CHECK(refused(at("fifo"), "--summary-json", "is a FIFO"));
  CHECK(fmbi_output_remove_stale(at("fifo")) == 0 &&
        !strcmp(fmbi_path_kind(at("fifo")), "a FIFO (named pipe)"));
  CHECK(symlink("old.csv", at("link")) == 0);
  CHECK(refused(at("link"), "-o", "is a symbolic link (to 'old.csv')"));
  CHECK(fmbi_output_remove_stale(at("link")) == 0 && holds(at("old.csv"), "old\n"));
  CHECK(mkdir(at("d"), 0777) == 0);
  CHECK(refused(at("d"), "-o", "is a directory"));
}

static void test_inputs(void) {
  put(at("arm.urdf"), "<robot/>\n");
  CHECK(link(at("arm.urdf"), at("hard.csv")) == 0);
  fmb_file_list *in = fmb_file_list_new();
  CHECK(in && fmb_file_list_add(in, at("arm.urdf"), "the URDF") == 0);
  CHECK(fmb_file_list_add(in, at("arm.urdf"), "twice") == 0 && in->n == 1);
  fmb_error err;
  CHECK(fmb_output_check(at("hard.csv"), "-o", in, NULL, &err) == FMB_ERR_INPUT &&
        strstr(err.msg, "is the URDF"));
  char other[600]; /* the same file through another path */
  snprintf(other, sizeof other, "%s/d/../arm.urdf", dir);
  CHECK(fmb_output_check(other, "-o", in, NULL, &err) == FMB_ERR_INPUT);
  CHECK(fmb_output_check(at("free.csv"), "-o", in, NULL, &err) == FMB_OK);
  fmb_file_list_free(in);
  const char *paths[3] = {at("a.csv"), NULL, at("a.csv")},
             *opts[3] = {"-o", "-x", "--summary-json"};
  CHECK(fmb_output_distinct(paths, opts, 3, &err) == FMB_ERR_INPUT &&
        !strcmp(err.where, "--summary-json"));
  paths[2] = at("b.json");
  CHECK(fmb_output_distinct(paths, opts, 3, &err) == FMB_OK);
}

static void test_write(void) {
  fmb_output o;
  fmb_error err;
  put(at("r.csv"), "earlier\n");
  CHECK(fmb_output_open(&o, at("r.csv"), NULL, "-o", &err) == FMB_OK);
  fputs("new\n", o.fp);
  CHECK(holds(at("r.csv"), "earlier\n")); /* written beside it */
  CHECK(fmb_output_commit(&o, &err) == FMB_OK && holds(at("r.csv"), "new\n"));
  CHECK(access(o.tmp, F_OK) != 0);
  /* the target turned into a link while the file was written: not renamed onto it */
  CHECK(fmb_output_open(&o, at("s.csv"), NULL, "-o", &err) == FMB_OK);
  fputs("new\n", o.fp);
  CHECK(symlink("old.csv", at("s.csv")) == 0);
  CHECK(fmb_output_commit(&o, &err) == FMB_ERR_INPUT && holds(at("old.csv"), "old\n"));
  CHECK(access(o.tmp, F_OK) != 0); /* its own temporary file removed */
  /* a named .partial: kept when the file is only closed; a second writer is refused */
  CHECK(fmb_output_open(&o, at("p.csv"), at("p.csv.partial"), "-o", &err) == FMB_OK);
  fputs("rows\n", o.fp);
  fflush(o.fp);
  pid_t pid = fork();
  if (pid == 0) {
    fmb_output o2;
    _exit(fmb_output_open(&o2, at("p.csv"), at("p.csv.partial"), "-o", &err) == FMB_ERR_INPUT &&
                  strstr(err.msg, "being written by another process")
              ? 0
              : 1);
  }
  int ws = 0;
  waitpid(pid, &ws, 0);
  CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 0);
  CHECK(holds(at("p.csv.partial"), "rows\n")); /* the refused writer did not empty it */
  CHECK(fmbi_output_close(&o, &err) == FMB_OK && holds(at("p.csv.partial"), "rows\n"));
  CHECK(fmbi_output_remove_stale(at("p.csv.partial")) == 1);
  /* a folder that does not exist: errno's text, FMB_ERR_IO */
  CHECK(fmb_output_open(&o, at("no/x.csv"), NULL, "-o", &err) == FMB_ERR_IO &&
        err.errnum == ENOENT && strstr(err.msg, strerror(ENOENT)));
}

static void test_dirs(void) {
  fmb_error err;
  CHECK(fmbi_output_dir(at("vtk/a/b"), "--vtk", 1, &err) == FMB_OK &&
        !strcmp(fmbi_path_kind(at("vtk/a/b")), "a directory"));
  CHECK(fmbi_output_dir(at("old.csv"), "--vtk", 1, &err) == FMB_ERR_INPUT &&
        strstr(err.msg, "is a regular file, not a directory"));
  CHECK(symlink("vtk", at("vlink")) == 0);
  CHECK(fmbi_output_dir(at("vlink"), "--vtk", 1, &err) == FMB_ERR_INPUT &&
        strstr(err.msg, "is a symbolic link"));
  CHECK(fmbi_output_dir(at("fifo"), "-o", 0, &err) == FMB_ERR_INPUT);
}

int main(void) {
  const char *tmp = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s/flexmb-output-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
  if (!mkdtemp(dir))
    return perror("mkdtemp"), 1;
  RUN_CASE(test_kinds());
  RUN_CASE(test_inputs());
  RUN_CASE(test_write());
  RUN_CASE(test_dirs());
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir); /* the test's own folder */
  if (system(cmd) != 0)
    fprintf(stderr, "could not remove %s\n", dir);
  TEST_MAIN_END();
}
