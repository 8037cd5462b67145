/* Load options (src/io/load_options.c, src/io/overrides.c, src/io/modal_share.c): overrides
 * applied through the options of each load, with no state between loads (two sets
 * interleaved, a load with the defaults after one with overrides); what a scenario keeps of
 * them (its mission read with its overrides after the caller's set is gone, the copy's
 * entries); a modal share reused across loads (the same parsed data, nothing parsed twice),
 * its absence (each load its own parse, the same numbers), and a file changed since it was
 * kept (parsed again); two threads loading at once, each with its own set. */
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flexmb/files.h"
#include "flexmb/mission.h"
#include "testutil.h"

static const char *shipped(const char *rel) {
  static char p[4][1024];
  static int k;
  k = (k + 1) % 4;
  snprintf(p[k], sizeof p[k], "%s/models/%s", FLEXMB_SOURCE_DIR, rel);
  return p[k];
}

static fmb_overrides *set_of(const char *a, const char *b) {
  fmb_error err;
  fmb_overrides *o = fmb_overrides_new();
  CHECK(o && fmb_overrides_add(o, a, &err) == FMB_OK);
  if (b)
    CHECK(fmb_overrides_add(o, b, &err) == FMB_OK);
  return o;
}

static fmb_scenario *load(const char *path, fmb_overrides *o, fmb_modal_share *share) {
  fmb_load_options lo;
  fmb_load_options_default(&lo);
  lo.overrides = o, lo.modal_share = share;
  fmb_error err;
  fmb_scenario *sc = fmb_scenario_load_opts(path, &lo, &err);
  if (!sc)
    fprintf(stderr, "load %s: %s\n", path, err.msg);
  CHECK(sc != NULL);
  return sc;
}

/* The mass of body name in the scenario's compiled model. */
static double mass(const fmb_scenario *sc, const char *name) {
  return fmb_model_body_mass(sc->model, fmb_model_find_body(sc->model, name));
}

static void test_defaults(void) {
  fmb_load_options lo;
  memset(&lo, 0xff, sizeof lo);
  fmb_load_options_default(&lo);
  CHECK(lo.overrides == NULL && lo.modal_share == NULL);
}

/* Two sets interleaved: each load gets its own set's values, scenario and model fields. */
static void test_interleaved(void) {
  const char *v1 = shipped("scenarios/V1.yaml");
  fmb_scenario *plain = load(v1, NULL, NULL);
  fmb_overrides *a = set_of("t_final=0.5", "model.bodies.B1.mass=1234");
  fmb_overrides *b = set_of("t_final=0.7", "model.bodies.B1.mass=2345");
  fmb_scenario *sa = load(v1, a, NULL), *sb = load(v1, b, NULL), *sa2 = load(v1, a, NULL);
  fmb_scenario *after = load(v1, NULL, NULL); /* the defaults after loads with overrides */
  fmb_error err;
  if (plain && sa && sb && sa2 && after) {
    CHECK_NEAR(sa->t_final, 0.5, 0);
    CHECK_NEAR(sb->t_final, 0.7, 0);
    CHECK_NEAR(sa2->t_final, 0.5, 0);
    CHECK_NEAR(mass(sa, "B1"), 1234, 0);
    CHECK_NEAR(mass(sb, "B1"), 2345, 0);
    CHECK_NEAR(mass(sa2, "B1"), 1234, 0);
    CHECK_NEAR(after->t_final, plain->t_final, 0);
    CHECK_NEAR(mass(after, "B1"), mass(plain, "B1"), 0);
    CHECK(plain->t_final != 0.5 && mass(plain, "B1") != 1234);
    CHECK(after->load.overrides == NULL); /* nothing kept of another load's set */
    /* each set records its own use */
    CHECK(fmb_overrides_check_used(a, &err) == FMB_OK);
    CHECK(fmb_overrides_check_used(b, &err) == FMB_OK);
    /* the scenario's copy lists the set it was read with, in order */
    CHECK(fmb_overrides_count(sb->load.overrides) == 2);
    if (fmb_overrides_count(sb->load.overrides) == 2) {
      CHECK(!strcmp(fmb_overrides_path(sb->load.overrides, 1), "model.bodies.B1.mass"));
      CHECK(!strcmp(fmb_overrides_value(sb->load.overrides, 1), "2345"));
    }
  }
  /* a set given to no load went nowhere */
  fmb_overrides *c = set_of("t_final=0.9", NULL);
  CHECK(fmb_overrides_check_used(c, &err) == FMB_ERR_INPUT);
  fmb_scenario *sc = load(v1, c, NULL);
  CHECK(fmb_overrides_check_used(c, &err) == FMB_OK);
  fmb_scenario_free(sc);
  fmb_overrides_free(c);
  /* the model loaders take the same options */
  fmb_load_options lo;
  fmb_load_options_default(&lo);
  fmb_overrides *m = set_of("model.bodies.B4.mass=77", NULL);
  lo.overrides = m;
  fmb_model *mo = fmb_model_load_opts(shipped("pre_impact_rigid.yaml"), &lo, &err);
  fmb_model *md = fmb_model_load(shipped("pre_impact_rigid.yaml"), &err);
  CHECK(mo && md);
  if (mo && md) {
    CHECK_NEAR(fmb_model_body_mass(mo, fmb_model_find_body(mo, "B4")), 77, 0);
    CHECK(fmb_model_body_mass(md, fmb_model_find_body(md, "B4")) != 77);
  }
  fmb_model_free(mo), fmb_model_free(md);
  fmb_overrides_free(m);
  fmb_scenario_free(plain), fmb_scenario_free(sa), fmb_scenario_free(sb);
  fmb_scenario_free(sa2), fmb_scenario_free(after);
  fmb_overrides_free(a), fmb_overrides_free(b);
}

/* A mission is read with the overrides its scenario was loaded with, the caller's set gone. */
static void test_mission_keeps_overrides(void) {
  const char *path = shipped("scenarios/berthing_fast.yaml");
  fmb_overrides *o = set_of("mission.plan.duration=33", NULL);
  fmb_scenario *sc = load(path, o, NULL), *plain = load(path, NULL, NULL);
  fmb_overrides_free(o); /* the scenario keeps its own copy */
  fmb_mission *ms = malloc(sizeof *ms), *mp = malloc(sizeof *mp);
  fmb_error err;
  CHECK(sc && plain && ms && mp);
  if (sc && plain && ms && mp) {
    CHECK(fmb_mission_load(sc, ms, &err) == FMB_OK);
    CHECK(fmb_mission_load(plain, mp, &err) == FMB_OK);
    CHECK_NEAR(ms->t_move, 33, 0);
    CHECK(mp->t_move != 33);
  }
  free(ms), free(mp);
  fmb_scenario_free(sc), fmb_scenario_free(plain);
}

/* The modal data of body name in the scenario's model spec are not reachable from the
 * compiled model; the share is observed through a model spec load. */
static fmb_modal *spec_modal(const fmb_model_spec *s, const char *name) {
  for (int i = 0; s && i < s->n_bodies; i++)
    if (!strcmp(s->bodies[i].name, name))
      return s->bodies[i].modal;
  return NULL;
}

static fmb_model_spec *spec_load(const char *path, fmb_modal_share *share) {
  fmb_load_options lo;
  fmb_load_options_default(&lo);
  lo.modal_share = share;
  fmb_error err;
  fmb_model_spec *s = fmb_model_spec_load_opts(path, &lo, &err);
  CHECK(s != NULL);
  return s;
}

static void test_share(void) {
  const char *model = shipped("post_impact_flex.yaml"); /* robot and target wings */
  fmb_modal_share *share = fmb_modal_share_new();
  CHECK(share && fmb_modal_share_count(share) == 0 && fmb_modal_share_count(NULL) == 0);
  fmb_model_spec *s1 = spec_load(model, share);
  CHECK(fmb_modal_share_count(share) == 2); /* the two wing files, each parsed once */
  fmb_model_spec *s2 = spec_load(model, share);
  CHECK(fmb_modal_share_count(share) == 2); /* the second load parsed nothing */
  fmb_model_spec *n1 = spec_load(model, NULL), *n2 = spec_load(model, NULL);
  fmb_modal *a1 = spec_modal(s1, "B2"), *a2 = spec_modal(s2, "B2");
  fmb_modal *b1 = spec_modal(n1, "B2"), *b2 = spec_modal(n2, "B2");
  CHECK(a1 && a2 && b1 && b2);
  if (a1 && a2 && b1 && b2) {
    CHECK(a1 == a2);             /* with the share: the one parse */
    CHECK(b1 != b2 && b1 != a1); /* without: a parse each */
    CHECK(a1->n_nodes == b1->n_nodes && a1->n_modes == b1->n_modes);
    CHECK(memcmp(a1->phi, b1->phi, sizeof(double) * 3 * a1->n_nodes * a1->n_modes) == 0);
    CHECK(memcmp(a1->freq_hz, b1->freq_hz, sizeof(double) * a1->n_modes) == 0);
  }
  /* a scenario loaded with the share keeps it: freeing the maker's leaves it usable */
  fmb_scenario *sc = load(shipped("scenarios/berthing_fast.yaml"), NULL, share);
  CHECK(sc && sc->load.modal_share == share);
  fmb_modal_share_free(share);
  fmb_mission *ms = malloc(sizeof *ms);
  fmb_error err;
  if (sc && ms)
    CHECK(fmb_mission_load(sc, ms, &err) == FMB_OK);
  free(ms);
  fmb_scenario_free(sc); /* the last use: the share goes */
  fmb_model_spec_free(s1), fmb_model_spec_free(s2);
  fmb_model_spec_free(n1), fmb_model_spec_free(n2);
}

/* A modal file changed since the share kept it is parsed again. */
static void test_share_changed_file(void) {
  char dir[256], cmd[1200];
  snprintf(dir, sizeof dir, "%s/flexmb-load-opts-XXXXXX",
           getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
  CHECK(mkdtemp(dir) != NULL);
  snprintf(cmd, sizeof cmd, "cp '%s' '%s/m.yaml' && mkdir '%s/wings' && cp '%s' '%s' '%s/wings/'",
           shipped("post_impact_flex.yaml"), dir, dir, shipped("wings/robot_wing.fmbmodal.yaml"),
           shipped("wings/target_wing.fmbmodal.yaml"), dir);
  CHECK(system(cmd) == 0);
  char model[512], wing[512];
  snprintf(model, sizeof model, "%s/m.yaml", dir);
  snprintf(wing, sizeof wing, "%s/wings/robot_wing.fmbmodal.yaml", dir);
  fmb_modal_share *share = fmb_modal_share_new();
  fmb_model_spec *s1 = spec_load(model, share);
  struct timespec ts[2] = {{0, UTIME_OMIT}, {1000000000, 0}}; /* a new modification time */
  CHECK(utimensat(AT_FDCWD, wing, ts, 0) == 0);
  fmb_model_spec *s2 = spec_load(model, share);
  CHECK(spec_modal(s1, "B2") && spec_modal(s1, "B2") != spec_modal(s2, "B2"));
  CHECK(spec_modal(s1, "B11") && spec_modal(s1, "B11") == spec_modal(s2, "B11"));
  CHECK(fmb_modal_share_count(share) == 3); /* the changed file kept again */
  fmb_model_spec_free(s1), fmb_model_spec_free(s2);
  fmb_modal_share_free(share);
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  CHECK(system(cmd) == 0);
}

/* Loads of V1 with the set "t_final=T" in a thread of its own: 1 when each got T. */
typedef struct loader {
  double t_final;
  int ok;
} loader;

static void *load_many(void *arg) {
  loader *w = arg;
  char spec[64], path[1024]; /* (shipped()'s buffers are not the threads') */
  snprintf(spec, sizeof spec, "t_final=%g", w->t_final);
  snprintf(path, sizeof path, "%s/models/scenarios/V1.yaml", FLEXMB_SOURCE_DIR);
  fmb_overrides *o = fmb_overrides_new(); /* (no CHECK here: its counts are the main thread's) */
  fmb_error e0;
  w->ok = o && fmb_overrides_add(o, spec, &e0) == FMB_OK;
  fmb_load_options lo;
  fmb_load_options_default(&lo);
  lo.overrides = o;
  for (int k = 0; k < 20; k++) {
    fmb_error err;
    fmb_scenario *sc = fmb_scenario_load_opts(path, &lo, &err);
    w->ok &= sc && sc->t_final == w->t_final;
    fmb_scenario_free(sc);
  }
  fmb_overrides_free(o);
  return NULL;
}

static void test_threads(void) {
  loader w[2] = {{0.25, 0}, {0.75, 0}};
  pthread_t th[2];
  for (int k = 0; k < 2; k++)
    CHECK(pthread_create(&th[k], NULL, load_many, &w[k]) == 0);
  for (int k = 0; k < 2; k++)
    CHECK(pthread_join(th[k], NULL) == 0);
  CHECK(w[0].ok && w[1].ok);
}

int main(void) {
  RUN_CASE(test_defaults());
  RUN_CASE(test_interleaved());
  RUN_CASE(test_mission_keeps_overrides());
  RUN_CASE(test_share());
  RUN_CASE(test_share_changed_file());
  RUN_CASE(test_threads());
  TEST_MAIN_END();
}
