/* The work tree of the fuzz harnesses (fuzz_common.h). */
#include "fuzz_common.h"

#include <dirent.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char fuzz_table_scenario[] = "format: flexmb-scenario\n"
                                   "version: 1\n"
                                   "model: ../pre_impact_rigid.yaml\n"
                                   "t_final: 1\n"
                                   "dt: 0.01\n"
                                   "inputs:\n"
                                   "  H4: {table: {file: fuzz_table.csv, column: tau}}\n"
                                   "  H5: {table: {file: fuzz_table.csv}}\n";

const char fuzz_urdf_model[] = "format: flexmb-model\n"
                               "version: 1\n"
                               "urdf:\n"
                               "  - {file: fuzz.urdf, parent: B0}\n";

static char work[FMB_PATH_MAX];   /* flexmb-fuzz-XXXXXX */
static char models[FMB_PATH_MAX]; /* work/models */

static void die(const char *what, const char *path) {
  fprintf(stderr, "fuzz: %s %s\n", what, path);
  exit(2);
}

static void copy_file(const char *from, const char *to) {
  FILE *in = fopen(from, "rb"), *out = in ? fopen(to, "wb") : NULL;
  if (!in || !out)
    die("cannot copy", from);
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, in)) > 0)
    if (fwrite(buf, 1, n, out) != n)
      die("cannot write", to);
  fclose(in);
  if (fclose(out))
    die("cannot write", to);
}

/* Copy the files of dir whose names end in suffix into to. */
static void copy_dir(const char *dir, const char *suffix, const char *to) {
  DIR *d = opendir(dir);
  if (!d)
    die("cannot read the directory", dir);
  struct dirent *e;
  size_t ls = strlen(suffix);
  while ((e = readdir(d))) {
    size_t l = strlen(e->d_name);
    if (l <= ls || strcmp(e->d_name + l - ls, suffix))
      continue;
    char a[2 * FMB_PATH_MAX], b[2 * FMB_PATH_MAX];
    if ((size_t)snprintf(a, sizeof a, "%s/%s", dir, e->d_name) >= sizeof a ||
        (size_t)snprintf(b, sizeof b, "%s/%s", to, e->d_name) >= sizeof b)
      die("path too long:", e->d_name);
    copy_file(a, b);
  }
  closedir(d);
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw) {
  (void)st, (void)flag, (void)ftw;
  return remove(path);
}

static void remove_work(void) {
  if (work[0])
    nftw(work, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static void make_dir(const char *path) {
  if (mkdir(path, 0700))
    die("cannot create", path);
}

const char *fuzz_models_dir(void) {
  if (models[0])
    return models;
  const char *tmp = getenv("TMPDIR");
  if (!tmp || !tmp[0])
    tmp = "/tmp";
  /* room for the inputs' names below it: the readers take paths of < FMB_PATH_MAX bytes */
  if ((size_t)snprintf(work, sizeof work, "%s/flexmb-fuzz-XXXXXX", tmp) >= sizeof work - 64)
    die("the temporary directory's path is too long:", tmp);
  if (!mkdtemp(work))
    die("cannot create a directory in", tmp);
  atexit(remove_work);
  char wings[FMB_PATH_MAX], scenarios[FMB_PATH_MAX], studies[FMB_PATH_MAX];
  if (snprintf(models, sizeof models, "%s/models", work) < 0 ||
      snprintf(wings, sizeof wings, "%s/wings", models) < 0 ||
      snprintf(scenarios, sizeof scenarios, "%s/scenarios", models) < 0 ||
      snprintf(studies, sizeof studies, "%s/studies", models) < 0)
    die("cannot name the directories in", work);
  make_dir(models);
  make_dir(wings);
  make_dir(scenarios);
  make_dir(studies);
  copy_dir(FLEXMB_SOURCE_DIR "/models/scenarios", ".yaml", scenarios);
  copy_dir(FLEXMB_SOURCE_DIR "/models", ".yaml", models);
  copy_dir(FLEXMB_SOURCE_DIR "/tests/fuzz/models/wings", ".fmbmodal.yaml", wings);
  /* the tables the scenarios of tests/data name (tau.csv) */
  copy_dir(FLEXMB_SOURCE_DIR "/tests/data", ".csv", scenarios);
  return models;
}

void fuzz_write(const char *rel, const uint8_t *data, size_t size, char *path) {
  if (snprintf(path, FMB_PATH_MAX, "%s/%s", fuzz_models_dir(), rel) >= FMB_PATH_MAX)
    die("path too long:", rel);
  FILE *fp = fopen(path, "wb");
  if (!fp || (size && fwrite(data, 1, size, fp) != size) || fclose(fp))
    die("cannot write", path);
}

void fuzz_check_failure(const char *reader, const fmb_error *err, const char *path,
                        const uint8_t *data, size_t size) {
  const char *bad = NULL;
  long lines = 1; /* YAML's line breaks: \n, \r\n and a lone \r (an upper bound for CSV's) */
  for (size_t i = 0; i < size; i++)
    lines += data[i] == '\n' || (data[i] == '\r' && (i + 1 == size || data[i + 1] != '\n'));
  if (err->status == FMB_OK)
    bad = "failed with status FMB_OK";
  else if (!memchr(err->msg, '\0', sizeof err->msg) || !memchr(err->file, '\0', sizeof err->file) ||
           !memchr(err->where, '\0', sizeof err->where))
    bad = "left a field of the error record unterminated";
  else if (!err->msg[0])
    bad = "failed without a message";
  else if (err->status == FMB_ERR_INPUT && !err->file[0])
    bad = "reported an input error without naming the file";
  else if (err->line < 0 || (!strcmp(err->file, path) && err->line > lines + 1))
    bad = "reported a line the file does not have";
  if (!bad)
    return;
  char buf[2048];
  fprintf(stderr, "fuzz: %s %s: status %d, %s (file has %ld lines)\n", reader, bad,
          (int)err->status, fmb_error_format(err, buf, sizeof buf), lines);
  abort();
}
