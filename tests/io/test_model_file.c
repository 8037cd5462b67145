/* Tests of src/io/model_file.c: model files into specs (every field, defaults, errors with file
 * and line), and compiled models, including the shipped models of conventions §2-§4. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexmb/files.h"
#include "flexmb/run.h"
#include "testerror.h"
#include "testutil.h"

#define DATA(name) FLEXMB_TEST_DATA "/" name
#define MODELS(name) FLEXMB_SOURCE_DIR "/models/" name

static const fmb_body_spec *body(const fmb_model_spec *s, const char *name) {
  for (int i = 0; i < s->n_bodies; i++)
    if (!strcmp(s->bodies[i].name, name))
      return &s->bodies[i];
  return NULL;
}
static const fmb_hinge_spec *hinge(const fmb_model_spec *s, const char *name) {
  for (int i = 0; i < s->n_hinges; i++)
    if (!strcmp(s->hinges[i].name, name))
      return &s->hinges[i];
  return NULL;
}
static int same9(const double *a, const double *b) {
  return !memcmp(a, b, 9 * sizeof *a);
}

static const double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
static const double P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0};
static const double P2[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};

static void test_spec_ok(void) {
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(DATA("model_ok.yaml"), &e);
  CHECK(s != NULL);
  if (!s)
    return;
  CHECK(strstr(s->file, "model_ok.yaml") != NULL);
  CHECK(!strcmp(s->name, "loader test model"));
  CHECK(s->n_bodies == 4 && s->n_hinges == 4);
  const fmb_body_spec *b1 = body(s, "B1"), *b2 = body(s, "B2"), *b3 = body(s, "B3"),
                      *b4 = body(s, "B4");
  CHECK(b1 && b2 && b3 && b4);
  if (!b1 || !b2 || !b3 || !b4)
    return;
  CHECK(b1->line == 6 && b2->line == 9 && b3->line == 13 && b4->line == 21);
  const double I1[9] = {10, 0, 0, 0, 20, 0, 0, 0, 30};
  const double I2[9] = {3, 0.1, 0.2, 0.1, 4, 0.3, 0.2, 0.3, 5};
  const double I4[9] = {2, 0.5, 0, 0.5, 2, 0, 0, 0, 3};
  CHECK(b1->mass == 100 && same9(b1->inertia, I1) && b1->com[0] == 0 && !b1->modal);
  CHECK(b2->mass == 2.5 && same9(b2->inertia, I2) && b2->com[1] == 0.5);
  CHECK(same9(b4->inertia, I4));
  CHECK(b3->modal != NULL);
  if (b3->modal) {
    const fmb_modal *m = b3->modal;
    CHECK(m->n_modes == 1 && m->n_nodes == 2);
    CHECK(m->freq_hz[0] == 0.5661 && m->zeta[0] == 0.005);                   /* overrides applied */
    CHECK(m->node_pos[2] == -1.0 && m->node_pos[5] == -2.0);                 /* mirrored */
    CHECK(m->phi[(0 * 3 + 1) * 1] == 0.3 && m->phi[(1 * 3 + 1) * 1] == 0.4); /* mode 1, y */
  }
  /* the lines the compiler's messages use */
  CHECK(b2->mass_line == 10 && b2->inertia_line == 11 && b1->mass_line == 7);
  CHECK(b3->modal_line == 15 && b3->freq_line == 18 && b3->zeta_line == 19 && b3->tip_line == 20);
  CHECK(b3->mass_line == 0 && b1->freq_line == 0 && b1->modal_line == 0);
  CHECK(b3->modal && strstr(b3->modal->src.file, "modal_clamped.fmbmodal.yaml") &&
        b3->modal->src.freq_line == 8 && b3->modal->src.node_row == 15);
  CHECK(b3->has_tip && b3->tip_point[0] == -0.5 && b3->tip_point[2] == -2);
  CHECK(!b1->has_tip);

  const fmb_hinge_spec *h1 = hinge(s, "H1"), *h2 = hinge(s, "H2"), *h3 = hinge(s, "H3"),
                       *h4 = hinge(s, "H4");
  CHECK(h1 && h2 && h3 && h4);
  if (!h1 || !h2 || !h3 || !h4)
    return;
  CHECK(h1->line == 25 && h2->line == 29 && h3->line == 37 && h4->line == 42);
  CHECK(h1->type == FMB_HINGE_FREE && !strcmp(h1->parent, "B0") && !strcmp(h1->child, "B1"));
  const char *free_names[6] = {"x1", "y1", "z1", "alpha1", "beta1", "gamma1"};
  for (int i = 0; i < 6; i++)
    CHECK(!strcmp(h1->coord[i], free_names[i])); /* defaults */
  CHECK(same9(h1->D0, E));
  CHECK(h2->type == FMB_HINGE_REVOLUTE && same9(h2->D0, P1) && !strcmp(h2->coord[0], "theta1"));
  CHECK(h2->p[0] == 0.9 && h2->p[1] == 1.1 && h2->a[2] == 0.15);
  CHECK(!strcmp(h3->coord[0], "q3") && same9(h3->D0, E) && h3->p[2] == -0.75 && h3->a[2] == 0);
  CHECK(same9(h4->D0, P2) && !strcmp(h4->coord[0], "q4") && !strcmp(h4->parent, "B2"));
  CHECK(h2->D0_line == 33 && h4->D0_line == 46 && h1->D0_line == 0);
  CHECK(s->has_end_effector && !strcmp(s->ee_body, "B2") && s->ee_offset[2] == 0.44);
  fmb_model_spec_free(s);

  fmb_model *m = fmb_model_load(DATA("model_ok.yaml"), &e);
  CHECK(m != NULL);
  if (m) {
    CHECK(fmb_model_nbody(m) == 4);
    CHECK(fmb_model_ny(m) == 6 + 1 + (1 + 1) + 1);
    CHECK(fmb_model_find_coord(m, "theta1") >= 0 && fmb_model_find_coord(m, "q4") >= 0);
    CHECK_NEAR(fmb_model_total_mass(m), 100 + 2.5 + 8 + 1, 1e-12);
    /* a flexible body's mass is the compiler's sum of its node masses */
    CHECK(fmb_model_body_mass(m, fmb_model_find_body(m, "B3")) == 8.0);
  }
  fmb_model_free(m);
}

static void test_loader_errors(void) {
  fmb_error e;
  CHECK(fmb_model_spec_load(DATA("no_such_model.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_IO, "no_such_model.yaml", 0, "cannot open");
  CHECK(fmb_model_load(DATA("no_such_model.yaml"), &e) == NULL);
  CHECK(e.status == FMB_ERR_IO);

  CHECK(fmb_model_spec_load(DATA("model_malformed.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_malformed.yaml", 5, "YAML syntax error");

  /* judged by the compiler, at the field's line (test_judged_once) */
  CHECK(fmb_model_load(DATA("model_negative_mass.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_negative_mass.yaml", 10, "mass must be > 0, got -15");
  CHECK(!strcmp(e.where, "B2"));
  char buf[2048];
  fmb_error_format(&e, buf, sizeof buf);
  CHECK(strstr(buf, "model_negative_mass.yaml:10: B2: mass must be > 0, got -15"));

  CHECK(fmb_model_spec_load(DATA("model_nan.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_nan.yaml", 10, "finite number, got 'nan'");

  CHECK(fmb_model_spec_load(DATA("model_missing_field.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_missing_field.yaml", 29, "missing required field 'child'");
  CHECK(strstr(e.where, "H2") != NULL);

  CHECK(fmb_model_spec_load(DATA("model_unknown_key.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_unknown_key.yaml", 12, "unknown field 'centroid'");

  CHECK(fmb_model_spec_load(DATA("model_wrong_len.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_wrong_len.yaml", 34, "p must have 3 values, found 2");

  CHECK(fmb_model_spec_load(DATA("model_flex_mass.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_flex_mass.yaml", 14, "flexible body");

  CHECK(fmb_model_spec_load(DATA("model_freq_count.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_freq_count.yaml", 18, "2 values but 1 mode is kept");

  CHECK(fmb_model_spec_load(DATA("model_modal_missing.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_IO, "model_modal_missing.yaml", 15, "no_such_file.fmbmodal.yaml");

  CHECK(fmb_model_load(DATA("model_dup_body.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_dup_body.yaml", 21, "used twice");
  CHECK(strstr(e.msg, "first at line") != NULL);

  CHECK(fmb_model_load(DATA("model_bad_d0.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_bad_d0.yaml", 46, "rotation matrix");
  CHECK(strstr(e.msg, "det = -1") != NULL && !strcmp(e.where, "H4"));

  /* the modal file's own error, with the body that asked for it */
  CHECK(fmb_model_spec_load(DATA("model_modal_unnorm.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "modal_unnormalized.fmbmodal.yaml", 17, "mass-normalized");
  CHECK(strstr(e.msg, "normalize: true") && strstr(e.msg, "body B3"));
  fmb_model_spec *s = fmb_model_spec_load(DATA("model_modal_normalize.yaml"), &e);
  CHECK(s != NULL);
  if (s) {
    const fmb_modal *m = body(s, "B3")->modal;
    CHECK(m && m->n_modes == 2 && fmb_modal_normalization_error(m) < 1e-14);
  }
  fmb_model_spec_free(s);
}

/* One document, no tags, anchors or aliases (yaml_read.c), each refused at its line; a
 * misspelt field is named with the one it resembles. */
#define BAD(name) FLEXMB_TEST_DATA "/bad/" name
static void test_yaml_rules(void) {
  fmb_error e;
  CHECK(fmb_model_spec_load(BAD("model_two_docs.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_two_docs.yaml", 10, "a second YAML document");
  CHECK(fmb_model_spec_load(BAD("model_tag.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_tag.yaml", 6, "tag '!!str' is not accepted");
  CHECK(!strcmp(e.where, "mass"));
  CHECK(fmb_model_spec_load(BAD("model_alias.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_alias.yaml", 6, "anchor '&I' is not accepted");
  CHECK(fmb_model_spec_load(BAD("model_misspelt_key.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_misspelt_key.yaml", 7, "did you mean 'inertia'?");
  CHECK(fmb_model_spec_load(BAD("model_modal_second_doc.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "modal_second_doc.fmbmodal.yaml", 13, "a second YAML document");
  /* an explicit end of the one document, a comment after it, and an explicit start */
  static const char *const texts[] = {
      "--- # the model\nformat: flexmb-model\nversion: 1\nbodies: [{name: B1, mass: 1, "
      "inertia: [1, 1, 1]}]\nhinges: [{name: H1, type: free, parent: B0, child: B1}]\n...\n"
      "# done\n\n",
      "format: flexmb-model\nversion: 1\nbodies: [{name: B1, mass: 1, inertia: [1, 1, 1]}]\n"
      "hinges: [{name: H1, type: free, parent: B0, child: B1}]\n---\n",
      "format: flexmb-model\nversion: 1\nbodies: [{name: B1, mass: 1, inertia: [1, 1, 1]}]\n"
      "hinges: [{name: H1, type: free, parent: B0, child: B1}]\n...\n%YAML 1.2\n---\n"};
  static const int second_line[] = {0, 5, 6};
  for (int k = 0; k < 3; k++) {
    FILE *fp = fopen("docs.yaml", "w");
    CHECK(fp != NULL);
    if (!fp)
      continue;
    fputs(texts[k], fp);
    fclose(fp);
    fmb_model_spec *s = fmb_model_spec_load("docs.yaml", &e);
    CHECK((s != NULL) == (second_line[k] == 0));
    if (!s)
      check_error(&e, FMB_ERR_INPUT, "docs.yaml", second_line[k], "a second YAML document");
    fmb_model_spec_free(s);
  }
  remove("docs.yaml");
}

/* The joint keys of a revolute or prismatic hinge (axis, damping, limits) and the prismatic
 * type: read into the spec and compiled, or refused at the field's line. Line 9 of the text
 * is the hinge's first extra line. */
static fmb_model_spec *load_joint_text(const char *type, const char *extra, fmb_error *e) {
  FILE *fp = fopen("joint.yaml", "w");
  CHECK(fp != NULL);
  if (!fp)
    return NULL;
  fprintf(fp,
          "format: flexmb-model\nversion: 1\n"
          "bodies: [{name: B1, mass: 10, inertia: [1, 1, 1]}, {name: B2, mass: 1, "
          "inertia: [1, 1, 1]}]\n"
          "hinges:\n  - {name: H1, type: free, parent: B0, child: B1}\n"
          "  - name: H2\n    type: %s\n    parent: B1\n%s    child: B2\n",
          type, extra);
  fclose(fp);
  fmb_model_spec *s = fmb_model_spec_load("joint.yaml", e);
  return s;
}

static void test_joint_keys(void) {
  fmb_error e;
  fmb_model_spec *s = load_joint_text(
      "prismatic",
      "    axis: [0, 3, 4]\n    damping: 0.5\n    limits: {lower: -0.2, upper: 0.3, effort: 40}\n",
      &e);
  CHECK(s != NULL);
  if (s) {
    const fmb_hinge_spec *h = &s->hinges[1];
    CHECK(h->type == FMB_HINGE_PRISMATIC && !strcmp(h->coord[0], "s2"));
    CHECK(h->axis[0] == 0 && h->axis[1] == 3 && h->axis[2] == 4 && h->axis_line == 9);
    CHECK(h->damping == 0.5 && h->damping_line == 10);
    CHECK(h->has_limits && h->lower == -0.2 && h->upper == 0.3 && h->effort == 40);
    CHECK(h->limits_line == 11);
    fmb_model *m = fmb_model_compile(s, &e);
    CHECK(m != NULL);
    if (m) {
      double u[3], lo, up;
      fmb_model_hinge_axis(m, 1, u);
      CHECK_NEAR(u[0], 0, 0);
      CHECK_NEAR(u[1], 0.6, 1e-15);
      CHECK_NEAR(u[2], 0.8, 1e-15);
      CHECK(fmb_model_hinge_type(m, 1) == FMB_HINGE_PRISMATIC && fmb_model_ny(m) == 7);
      CHECK(fmb_model_hinge_limits(m, 1, &lo, &up) == 1 && lo == -0.2 && up == 0.3);
      CHECK(fmb_model_hinge_damping(m, 1) == 0.5 && fmb_model_hinge_effort(m, 1) == 40);
      CHECK(!strcmp(fmb_model_coord_name(m, 6), "s2"));
      /* tau_s2 is a column (a force, N) */
      char cols[512][FMB_NAME_MAX];
      int nc = fmb_csv_columns(m, cols, 512), found = 0;
      for (int k = 0; k < nc; k++)
        found |= !strcmp(cols[k], "tau_s2");
      CHECK(found);
    }
    fmb_model_free(m);
  }
  fmb_model_spec_free(s);
  s = load_joint_text("prismatic", "    coord: slide\n    limits: {effort: 5}\n", &e);
  CHECK(s && !strcmp(s->hinges[1].coord[0], "slide") && !s->hinges[1].has_limits &&
        s->hinges[1].effort == 5);
  fmb_model_spec_free(s);
  static const struct {
    const char *type, *extra;
    int line;
    const char *msg;
  } bad[] = {
      {"slider", "", 7, "type must be free, revolute, prismatic or fixed"},
      {"revolute", "    axis: [0, 0, 0]\n", 9, "axis must not be zero"},
      {"revolute", "    axis: [1, 0]\n", 9, "axis must have 3 values, found 2"},
      {"prismatic", "    axis: [1, nan, 0]\n", 9, "finite number"},
      {"fixed", "    axis: [1, 0, 0]\n", 9, "axis is for revolute and prismatic hinges"},
      {"free", "    damping: 1\n", 9, "damping is for revolute and prismatic hinges"},
      {"revolute", "    damping: -1\n", 9, "damping must be >= 0, got -1"},
      {"prismatic", "    limits: [1, 2]\n", 9, "limits"},
      {"prismatic", "    limits: {lower: 1}\n", 9, "limits.lower is given without limits.upper"},
      {"prismatic", "    limits:\n      upper: 1\n", 10,
       "limits.upper is given without limits.lower"},
      {"revolute", "    limits: {lower: 2, upper: 1}\n", 9,
       "limits.lower (2) must not exceed limits.upper (1)"},
      {"revolute", "    limits: {effort: -3}\n", 9, "limits.effort must be >= 0, got -3"},
      {"revolute", "    limits: {lowr: 1, upper: 2}\n", 9, "did you mean 'lower'"},
      {"free", "    coord: s\n", 9, "coord (1 name) is for revolute and prismatic hinges"},
      {"prismatic", "    axisx: [0, 0, 1]\n", 9, "did you mean 'axis'"},
  };
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    s = load_joint_text(bad[k].type, bad[k].extra, &e);
    CHECK(s == NULL);
    if (s) {
      fprintf(stderr, "case %zu was accepted\n", k);
      fmb_model_spec_free(s);
      continue;
    }
    check_error(&e, FMB_ERR_INPUT, "joint.yaml", bad[k].line, bad[k].msg);
  }
  remove("joint.yaml");
}

/* Values beyond their bounds, names that would be cut in the output columns, and the lines of
 * the end effector and of misspelt bodies (with the body meant). */
static void test_bounds_and_names(void) {
  fmb_error e;
  static const struct {
    const char *file, *words;
    int line;
  } cases[] = {
      {"model_mass_huge.yaml", "|mass| <= 1e+12 kg", 6},
      {"model_freq_huge.yaml", "frequencies_hz[0] (mode 1) must be at most 1e+09", 8},
      {"model_ee_missing.yaml", "body 'B20' does not exist (did you mean 'B2'?)", 10},
      {"model_long_coord.yaml", "has 47 characters: at most 42", 9},
      {"model_parent_misspelt.yaml", "parent body 'B11' does not exist (did you mean 'B1'?)", 9}};
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/bad/%s", FLEXMB_TEST_DATA, cases[k].file);
    CHECK(fmb_model_load(path, &e) == NULL);
    check_error(&e, FMB_ERR_INPUT, cases[k].file, cases[k].line, cases[k].words);
  }
}

static void test_compile_errors(void) {
  fmb_error e;
  /* the loader accepts these; the compiler rejects them at the recorded line */
  fmb_model_spec *s = fmb_model_spec_load(DATA("model_nonpd.yaml"), &e);
  CHECK(s != NULL);
  fmb_model_spec_free(s);
  CHECK(fmb_model_load(DATA("model_nonpd.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_nonpd.yaml", 9, "B2");
  CHECK(strstr(e.msg, "positive definite") != NULL);

  CHECK(fmb_model_load(DATA("model_unknown_parent.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_unknown_parent.yaml", 42, "B99");
  CHECK(strstr(e.where, "H4") != NULL || strstr(e.msg, "H4") != NULL);
}

/* The shipped models of conventions §2-§4 (rigid-wing variants). */
static void test_shipped_models(void) {
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(MODELS("post_impact_rigid.yaml"), &e);
  CHECK(s != NULL);
  if (!s)
    return;
  const char *bodies[13] = {"B1", "B2", "B3",  "B4",   "B5",  "B6", "B7",
                            "B8", "B9", "B10", "B10p", "B11", "B12"};
  const char *hinges[13] = {"H1", "H2", "H3",  "H4",  "H5",  "H6", "H7",
                            "H8", "H9", "H10", "W10", "H11", "H12"};
  CHECK(s->n_bodies == 13 && s->n_hinges == 13);
  for (int i = 0; i < 13 && i < s->n_bodies; i++)
    CHECK(!strcmp(s->bodies[i].name, bodies[i]));
  for (int i = 0; i < 13 && i < s->n_hinges; i++)
    CHECK(!strcmp(s->hinges[i].name, hinges[i]));
  const double link_mass[7] = {15, 15, 30, 30, 15, 15, 30};
  for (int i = 0; i < 7; i++)
    CHECK(s->bodies[3 + i].mass == link_mass[i]);
  const fmb_body_spec *b2 = body(s, "B2"), *b3 = body(s, "B3"), *b11 = body(s, "B11");
  double m2 = 30 * 8.88 * 2.33 * 0.025, L = 8.88, w = 2.33, c = 0.025;
  CHECK_NEAR(b2->mass, m2, 1e-13);
  CHECK_NEAR(b2->inertia[0], m2 * (L * L + c * c) / 12, 1e-12);
  CHECK_NEAR(b2->inertia[4], m2 * (L * L + w * w) / 12, 1e-12);
  CHECK_NEAR(b2->inertia[8], m2 * (w * w + c * c) / 12, 1e-13);
  CHECK(b2->com[2] == 4.44 && b3->com[2] == -4.44 && same9(b2->inertia, b3->inertia));
  double m11 = 30 * 16.262 * 2.29 * 0.025, L11 = 16.262, w11 = 2.29;
  CHECK_NEAR(b11->mass, m11, 1e-13);
  CHECK_NEAR(b11->inertia[0], m11 * (L11 * L11 + c * c) / 12, 1e-11);
  CHECK_NEAR(b11->inertia[4], m11 * (L11 * L11 + w11 * w11) / 12, 1e-11);
  CHECK_NEAR(b11->inertia[8], m11 * (w11 * w11 + c * c) / 12, 1e-12);
  CHECK(b11->com[2] == 8.131 && body(s, "B12")->com[2] == -8.131);
  CHECK(body(s, "B10p")->mass == 5000 && body(s, "B10p")->inertia[8] == 300);
  /* hinge table of conventions §3 */
  const fmb_hinge_spec *h;
  CHECK((h = hinge(s, "H4")) && same9(h->D0, P1) && h->p[0] == 0.9 && h->p[1] == 1.1 &&
        h->a[2] == 0.15 && !strcmp(h->coord[0], "theta1"));
  CHECK((h = hinge(s, "H6")) && same9(h->D0, P1) && h->p[1] == -0.15 && h->a[1] == 1.15 &&
        h->a[2] == -0.15);
  CHECK((h = hinge(s, "H8")) && same9(h->D0, E) && h->p[1] == 1.15 && h->a[2] == -0.15);
  CHECK((h = hinge(s, "H10")) && same9(h->D0, P2) && h->a[2] == 0.25 &&
        !strcmp(h->coord[0], "theta7"));
  CHECK((h = hinge(s, "W10")) && h->type == FMB_HINGE_FIXED && same9(h->D0, P1) &&
        h->p[2] == 0.44 && h->a[0] == 1.8);
  CHECK((h = hinge(s, "H11")) && same9(h->D0, P1) && h->p[1] == 1.05 &&
        !strcmp(h->parent, "B10p") && !strcmp(h->coord[0], "q11"));
  CHECK((h = hinge(s, "H12")) && h->p[1] == -1.05 && !strcmp(h->coord[0], "q12"));
  CHECK(s->has_end_effector && !strcmp(s->ee_body, "B10") && s->ee_offset[2] == 0.44);
  fmb_model_spec_free(s);

  fmb_model *pre = fmb_model_load(MODELS("pre_impact_rigid.yaml"), &e);
  fmb_model *post = fmb_model_load(MODELS("post_impact_rigid.yaml"), &e);
  CHECK(pre != NULL && post != NULL);
  if (pre) {
    CHECK(fmb_model_nbody(pre) == 10 && fmb_model_ny(pre) == 15);
    CHECK_NEAR(fmb_model_total_mass(pre), 1500 + 2 * 15.5178 + 150, 1e-9);
  }
  if (post) {
    CHECK(fmb_model_nbody(post) == 12 && fmb_model_ny(post) == 17);
    CHECK_NEAR(fmb_model_total_mass(post), 1500 + 2 * 15.5178 + 150 + 5000 + 2 * 27.929985, 1e-9);
  }
  fmb_model_free(pre);
  fmb_model_free(post);
}

static void test_error_record(void) {
  fmb_error e;
  char buf[256];
  fmb_error_clear(&e);
  CHECK(e.status == FMB_OK && e.line == 0 && isnan(e.time) && !e.file[0]);
  snprintf(e.msg, sizeof e.msg, "singular Z");
  e.status = FMB_ERR_NUMERIC;
  e.time = 1.5;
  CHECK(!strcmp(fmb_error_format(&e, buf, sizeof buf), "singular Z (at t = 1.5 s)"));
  snprintf(e.file, sizeof e.file, "m.yaml");
  snprintf(e.where, sizeof e.where, "H4");
  e.time = NAN;
  CHECK(!strcmp(fmb_error_format(&e, buf, sizeof buf), "m.yaml: H4: singular Z"));
  e.line = 3;
  CHECK(!strcmp(fmb_error_format(&e, buf, sizeof buf), "m.yaml:3: H4: singular Z"));
  CHECK(!strcmp(fmb_status_name(FMB_ERR_IO), "I/O error"));
  CHECK(!strcmp(fmb_status_name(FMB_OK), "ok"));
}

/* Bodies naming one modal file (B2/B3, B11/B12) share one parse: each still gets its own
 * data, the same bytes as loading the file for it alone (mirrored for B3 and B12). */
static void same_modal(const fmb_modal *a, const fmb_modal *b) {
  CHECK(a && b && a != b);
  if (!a || !b)
    return;
  CHECK(a->n_nodes == b->n_nodes && a->n_modes == b->n_modes && a->n_attach == b->n_attach);
  size_t nn = (size_t)a->n_nodes, s = (size_t)a->n_modes;
  CHECK(!memcmp(a->node_pos, b->node_pos, 3 * nn * sizeof(double)));
  CHECK(!memcmp(a->node_mass, b->node_mass, nn * sizeof(double)));
  CHECK(!memcmp(a->phi, b->phi, 3 * nn * s * sizeof(double)));
  CHECK(!memcmp(a->freq_hz, b->freq_hz, s * sizeof(double)));
  CHECK(!memcmp(a->phi_t, b->phi_t, 3 * s * sizeof(double)));
  CHECK(!memcmp(a->phi_r, b->phi_r, 3 * s * sizeof(double)));
}

static void test_shared_modal_files(void) {
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(MODELS("post_impact_flex.yaml"), &e);
  CHECK(s != NULL);
  if (!s)
    return;
  const char *names[4] = {"B2", "B3", "B11", "B12"};
  const char *files[4] = {"robot_wing", "robot_wing", "target_wing", "target_wing"};
  for (int k = 0; k < 4; k++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/models/wings/%s.fmbmodal.yaml", FLEXMB_SOURCE_DIR, files[k]);
    fmb_modal_load_options o;
    fmb_modal_load_options_default(&o);
    o.n_modes = 3;
    o.mirror_z = k % 2; /* B3 and B12 mirror the file */
    fmb_modal *alone = fmb_modal_load(path, &o, &e);
    const fmb_body_spec *b = body(s, names[k]);
    CHECK(b != NULL);
    if (b)
      same_modal(b->modal, alone);
    fmb_modal_free(alone);
  }
  /* a copy is deep: changing one body's data leaves its twin alone */
  fmb_modal *b2 = (fmb_modal *)body(s, "B2")->modal;
  const fmb_modal *b3 = body(s, "B3")->modal;
  double f3 = b3->freq_hz[0];
  b2->freq_hz[0] += 1.0;
  CHECK(b3->freq_hz[0] == f3);
  fmb_model_spec_free(s);
}

/* Each check lives in one place: the loaders parse and locate, fmb_model_compile judges. These
 * files all load as specs, and the compiler rejects each at the line the loader recorded. */
static void test_judged_once(void) {
  static const char *const judged[] = {"model_negative_mass.yaml",  "model_dup_body.yaml",
                                       "model_bad_d0.yaml",         "model_freq_negative.yaml",
                                       "model_modal_bad_freq.yaml", "model_modal_zero_mass.yaml"};
  fmb_error e;
  for (int k = 0; k < 6; k++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", FLEXMB_TEST_DATA, judged[k]);
    fmb_model_spec *s = fmb_model_spec_load(path, &e);
    CHECK(s != NULL);
    if (!s) {
      fprintf(stderr, "  %s: the loader judged it\n", judged[k]);
      continue;
    }
    fmb_model *m = fmb_model_compile(s, &e);
    CHECK(m == NULL && e.status == FMB_ERR_INPUT && e.line > 0);
    fmb_model_free(m);
    fmb_model_spec_free(s);
  }

  /* a modal file's bad frequency: the compiler names the modal file and its line, the body,
   * and the model file's line that named the file */
  CHECK(fmb_model_load(DATA("model_modal_bad_freq.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "modal_bad_freq.fmbmodal.yaml", 8, "must be finite and >= 0");
  CHECK(!strcmp(e.where, "frequencies_hz") && strstr(e.msg, "mode 2") && strstr(e.msg, "got -5.3"));
  CHECK(strstr(e.msg, "(modal data of body B3, ") &&
        strstr(e.msg, "model_modal_bad_freq.yaml:15)"));
  /* a standalone load keeps the physical checks: the same file and line, no body */
  CHECK(fmb_modal_load(DATA("modal_bad_freq.fmbmodal.yaml"), NULL, &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "modal_bad_freq.fmbmodal.yaml", 8, "mode 2");
  CHECK(!strcmp(e.where, "frequencies_hz") && !strstr(e.msg, "body"));

  /* a frequency replaced in the model file is judged at that line */
  CHECK(fmb_model_load(DATA("model_freq_negative.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "model_freq_negative.yaml", 18, "frequencies_hz[0] (mode 1)");
  CHECK(!strcmp(e.where, "B3") && strstr(e.msg, "got -0.566"));

  /* a node of zero mass in a modal file (not mass-normalized either: the judgement of the
   * masses comes first), at the node's line */
  CHECK(fmb_model_load(DATA("model_modal_zero_mass.yaml"), &e) == NULL);
  check_error(&e, FMB_ERR_INPUT, "modal_zero_mass.fmbmodal.yaml", 15, "node mass must be > 0");
  CHECK(!strcmp(e.where, "nodes[0]") && strstr(e.msg, "body B3"));
}

/* A spec built in C gets the same judgement as a file: a bad frequency is rejected by
 * fmb_model_compile with the body named, and by fmb_modal_check on the data alone. */
static void test_judged_in_c(void) {
  fmb_body_spec b[2];
  fmb_hinge_spec h[2];
  fmb_model_spec s;
  memset(b, 0, sizeof b), memset(h, 0, sizeof h), memset(&s, 0, sizeof s);
  snprintf(s.file, sizeof s.file, "built in C");
  fmb_modal *md = fmb_modal_alloc(2, 1);
  CHECK(md != NULL);
  if (!md)
    return;
  md->node_mass[0] = md->node_mass[1] = 1.0;
  md->node_pos[2] = 1.0, md->node_pos[5] = 2.0;
  md->phi[0] = md->phi[1] = sqrt(0.5); /* x of mode 1 at both nodes */
  md->freq_hz[0] = -2.0;
  snprintf(b[0].name, sizeof b[0].name, "B1");
  b[0].mass = 10, b[0].inertia[0] = b[0].inertia[4] = b[0].inertia[8] = 1;
  snprintf(b[1].name, sizeof b[1].name, "B2");
  b[1].modal = md;
  b[1].line = 7;
  const char *c6[6] = {"x1", "y1", "z1", "alpha1", "beta1", "gamma1"};
  for (int j = 0; j < 2; j++) {
    snprintf(h[j].name, sizeof h[j].name, "H%d", j + 1);
    snprintf(h[j].parent, sizeof h[j].parent, "%s", j ? "B1" : "B0");
    snprintf(h[j].child, sizeof h[j].child, "%s", j ? "B2" : "B1");
    h[j].type = j ? FMB_HINGE_REVOLUTE : FMB_HINGE_FREE;
    h[j].D0[0] = h[j].D0[4] = h[j].D0[8] = 1;
    for (int k = 0; k < (j ? 1 : 6); k++)
      snprintf(h[j].coord[k], sizeof h[j].coord[k], "%s", j ? "q2" : c6[k]);
  }
  s.n_bodies = s.n_hinges = 2;
  s.bodies = b;
  s.hinges = h;
  fmb_error e;
  fmb_model *m = fmb_model_compile(&s, &e);
  CHECK(m == NULL);
  check_error(&e, FMB_ERR_INPUT, "built in C", 7, "frequencies_hz");
  CHECK(!strcmp(e.where, "B2") && strstr(e.msg, "mode 1") && strstr(e.msg, "got -2"));
  CHECK(fmb_modal_check(md, &e) == FMB_ERR_INPUT && !strcmp(e.where, "frequencies_hz"));
  md->freq_hz[0] = 2.0; /* the frequency was the only fault */
  CHECK(fmb_modal_check(md, &e) == FMB_OK);
  m = fmb_model_compile(&s, &e);
  CHECK(m != NULL);
  if (m)
    CHECK(fmb_model_body_mass(m, 1) == 2.0 && fmb_model_mode_omega(m, 1, 0) == 4.0 * M_PI);
  fmb_model_free(m);
  md->zeta[0] = NAN;
  CHECK(fmb_model_compile(&s, &e) == NULL && strstr(e.msg, "damping_ratios"));
  md->zeta[0] = 0;
  md->node_mass[1] = 0;
  CHECK(fmb_model_compile(&s, &e) == NULL && strstr(e.msg, "nodes[1]") &&
        strstr(e.msg, "node mass must be > 0"));
  fmb_modal_free(md);
}

/* The spec owns its modal data by reference counts: bodies that take one file as read share
 * one parse; a body that mirrors or replaces values has its own copy; a reference of your own
 * outlives the spec. */
static void test_modal_ownership(void) {
  fmb_error e;
  fmb_model_spec *s = fmb_model_spec_load(DATA("model_modal_shared.yaml"), &e);
  CHECK(s != NULL);
  if (!s)
    return;
  fmb_modal *m2 = s->bodies[1].modal, *m3 = s->bodies[2].modal, *m4 = s->bodies[3].modal,
            *m5 = s->bodies[4].modal;
  CHECK(m2 && m2 == m3 && m2->refs == 2);
  CHECK(m4 && m4 != m2 && m4->refs == 1 && m4->node_pos[2] == -m2->node_pos[2]);
  CHECK(m5 && m5 != m2 && m5->refs == 1 && m5->freq_hz[1] == 2.0 && m2->freq_hz[1] == 5.31);
  fmb_model *m = fmb_model_compile(s, &e);
  CHECK(m != NULL && fmb_model_ny(m) == 6 + 4 * 3);
  fmb_model_free(m);
  fmb_modal *mine = fmb_modal_ref(m2);
  CHECK(mine == m2 && m2->refs == 3);
  fmb_model_spec_free(s);
  CHECK(mine->refs == 1 && mine->n_nodes == 2 && mine->node_mass[1] == 4.0);
  fmb_modal_free(mine);
}

/* A beam body with the flexible keys given in `keys` (the model file text's flexible mapping
 * continues with them), compiled; NULL and *e on failure. */
static fmb_model *load_beam_text(const char *keys, fmb_error *e) {
  FILE *fp = fopen("beam.yaml", "w");
  if (!fp)
    return NULL;
  fprintf(fp,
          "format: flexmb-model\nversion: 1\nbodies:\n  - name: B2\n    flexible:\n"
          "      modal: %s/models/beams/krb_beam.fmbmodal.yaml\n%s"
          "hinges: [{name: H2, type: revolute, parent: B0, child: B2}]\n",
          FLEXMB_SOURCE_DIR, keys);
  fclose(fp);
  fmb_model *m = fmb_model_load("beam.yaml", e);
  remove("beam.yaml");
  return m;
}

/* Rayleigh and structural damping give zeta_i = alpha/(2 omega_i) + beta omega_i/2 and eta/2;
 * one damping model at a time; geometric_stiffening needs the modal file's block (the plate
 * files have none). */
static void test_damping_and_stiffening_keys(void) {
  fmb_error e;
  fmb_model *m = load_beam_text("      rayleigh_damping: [0.05, 0.002]\n", &e);
  CHECK(m != NULL);
  for (int k = 0; m && k < 8; k++) {
    double om = fmb_model_mode_omega(m, 0, k);
    CHECK_NEAR(fmb_model_mode_zeta(m, 0, k), 0.05 / (2 * om) + 0.002 * om / 2, 1e-15);
  }
  fmb_model_free(m);
  m = load_beam_text("      structural_damping: 0.01\n      geometric_stiffening: true\n", &e);
  CHECK(m != NULL);
  for (int k = 0; m && k < 8; k++)
    CHECK(fmb_model_mode_zeta(m, 0, k) == 0.005);
  fmb_model_free(m);
  m = load_beam_text(
      "      structural_damping: 0.01\n      damping_ratios: [0, 0, 0, 0, 0, 0, 0, 0]\n", &e);
  CHECK(m == NULL && strstr(e.msg, "give one of damping_ratios"));
  fmb_model_free(m);
  m = load_beam_text("      rayleigh_damping: [-1, 0]\n", &e);
  CHECK(m == NULL && strstr(e.msg, "must be >= 0"));
  fmb_model_free(m);
  FILE *fp = fopen("wing.yaml", "w");
  if (fp) {
    fprintf(fp,
            "format: flexmb-model\nversion: 1\nbodies:\n  - name: B2\n    flexible:\n"
            "      modal: %s/models/wings/robot_wing.fmbmodal.yaml\n      modes: 3\n"
            "      geometric_stiffening: true\n"
            "hinges: [{name: H2, type: revolute, parent: B0, child: B2}]\n",
            FLEXMB_SOURCE_DIR);
    fclose(fp);
    m = fmb_model_load("wing.yaml", &e);
    CHECK(m == NULL && e.line == 8 && strstr(e.msg, "geometric_stiffness block"));
    fmb_model_free(m);
    remove("wing.yaml");
  }
}

int main(void) {
  RUN_CASE(test_damping_and_stiffening_keys());
  RUN_CASE(test_shared_modal_files());
  RUN_CASE(test_spec_ok());
  RUN_CASE(test_loader_errors());
  RUN_CASE(test_yaml_rules());
  RUN_CASE(test_joint_keys());
  RUN_CASE(test_bounds_and_names());
  RUN_CASE(test_compile_errors());
  RUN_CASE(test_judged_once());
  RUN_CASE(test_judged_in_c());
  RUN_CASE(test_modal_ownership());
  RUN_CASE(test_shipped_models());
  RUN_CASE(test_error_record());
  TEST_MAIN_END();
}
