/* The library holds no mutable global state (src/io/number_format.c's powers of ten are
 * compile-time constants), so whole runs may go on in several threads at once: V2 and V3,
 * each loaded, integrated and written to CSV by fmb_run_scenario in its own thread, started
 * together and repeated, give CSVs byte-identical to the same runs done one after the
 * other. The two threads first format numbers outside the range of the exact integer path
 * (the shipped runs write none), which read the powers of ten: with a table filled on first
 * use, that first use would be a data race (seen by a -fsanitize=thread build). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/run.h"
#include "io/number_format.h"
#include "testmodels.h"
#include "testutil.h"

enum { NSCEN = 2, REPEAT = 4 };
static const char *const scen[NSCEN] = {"V2", "V3"};

/* Load scenario `name` and run it to csv; FMB_OK or the failing status (message on stderr). */
static fmb_status run_one(const char *name, const char *csv) {
  char rel[256];
  snprintf(rel, sizeof rel, "models/scenarios/%s.yaml", name);
  fmb_scenario *sc = tm_scenario(rel);
  if (!sc)
    return FMB_ERR_INPUT;
  fmb_run_report rep;
  fmb_error err;
  fmb_status st = fmb_run_scenario(sc, NULL, csv, &rep, &err);
  if (st != FMB_OK) {
    char buf[2048];
    fprintf(stderr, "%s: %s\n", name, fmb_error_format(&err, buf, sizeof buf));
  }
  fmb_scenario_free(sc);
  return st;
}

/* The whole file, or NULL; *n gets its size. */
static char *slurp(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = len >= 0 ? malloc((size_t)len + 1) : NULL;
  if (buf && fread(buf, 1, (size_t)len, f) != (size_t)len) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  *n = buf ? (size_t)len : 0;
  return buf;
}

static int same_file(const char *a, const char *b) {
  size_t na, nb;
  char *x = slurp(a, &na), *y = slurp(b, &nb);
  int same = x && y && na == nb && na > 0 && memcmp(x, y, na) == 0;
  free(x);
  free(y);
  return same;
}

typedef struct {
  int scen;
  pthread_barrier_t *start;
  int format_differs; /* values whose text is not %.17g's */
  fmb_status st[REPEAT];
} worker;

/* Format tiny and huge values (the long double path) and count those that differ from
 * %.17g. */
static int format_far_values(int seed) {
  int differs = 0;
  for (int i = 0; i < 2000; i++) {
    double mant = 1.0 + (double)((i * 7919 + seed) % 100003) / 100003.0;
    double x = ldexp(mant, (i % 2 ? 150 : -150) + (i * 13) % 700 * (i % 2 ? 1 : -1));
    char buf[64], ref[64];
    fmbi_format_double(buf, x);
    snprintf(ref, sizeof ref, "%.17g", x);
    differs += strcmp(buf, ref) != 0;
  }
  return differs;
}

static void par_name(char *out, size_t n, int s, int r) {
  snprintf(out, n, "threads_par_%s_%d.csv", scen[s], r);
}

static void *work(void *arg) {
  worker *w = arg;
  pthread_barrier_wait(w->start); /* both threads begin together */
  w->format_differs = format_far_values(w->scen);
  for (int r = 0; r < REPEAT; r++) {
    char csv[128];
    par_name(csv, sizeof csv, w->scen, r);
    w->st[r] = run_one(scen[w->scen], csv);
  }
  return NULL;
}

int main(void) {
  /* the threads first, so that no lazily built table could be ready before they start */
  pthread_barrier_t start;
  CHECK(pthread_barrier_init(&start, NULL, NSCEN) == 0);
  worker w[NSCEN];
  pthread_t th[NSCEN];
  for (int s = 0; s < NSCEN; s++) {
    w[s].scen = s;
    w[s].start = &start;
    CHECK(pthread_create(&th[s], NULL, work, &w[s]) == 0);
  }
  for (int s = 0; s < NSCEN; s++)
    CHECK(pthread_join(th[s], NULL) == 0);
  pthread_barrier_destroy(&start);
  char seq[NSCEN][128];
  for (int s = 0; s < NSCEN; s++) {
    snprintf(seq[s], sizeof seq[s], "threads_seq_%s.csv", scen[s]);
    CHECK(run_one(scen[s], seq[s]) == FMB_OK);
  }
  for (int s = 0; s < NSCEN; s++)
    CHECK(w[s].format_differs == 0);
  for (int s = 0; s < NSCEN; s++)
    for (int r = 0; r < REPEAT; r++) {
      char csv[128];
      par_name(csv, sizeof csv, s, r);
      CHECK(w[s].st[r] == FMB_OK);
      int same = same_file(seq[s], csv);
      CHECK(same);
      if (!same)
        fprintf(stderr, "%s differs from %s\n", csv, seq[s]);
      else
        remove(csv);
    }
  TEST_MAIN_END();
}
