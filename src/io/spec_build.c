/* Model descriptions and modal data generated in code (files.h): the trees of the engine's
 * tests, the serial chains of the benchmarks and their synthetic modal data; a spec is owned as
 * a loaded one is (fmb_model_spec_free). */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexmb/files.h"
#include "io/spec_build.h"

fmb_model_spec *fmb_model_spec_tree(int n, const int *parent, const fmb_hinge_type *type,
                                    const char *label) {
  if (n <= 0)
    return NULL;
  fmb_model_spec *sp = calloc(1, sizeof *sp);
  if (!sp)
    return NULL;
  sp->n_bodies = sp->n_hinges = n;
  sp->bodies = calloc((size_t)n, sizeof(fmb_body_spec));
  sp->hinges = calloc((size_t)n, sizeof(fmb_hinge_spec));
  if (!sp->bodies || !sp->hinges) {
    fmb_model_spec_free(sp);
    return NULL;
  }
  snprintf(sp->file, sizeof sp->file, "%s", label);
  for (int i = 0; i < n; i++) {
    fmb_body_spec *b = &sp->bodies[i];
    fmb_hinge_spec *h = &sp->hinges[i];
    snprintf(b->name, sizeof b->name, "B%d", i + 1);
    snprintf(h->name, sizeof h->name, "H%d", i + 1);
    snprintf(h->child, sizeof h->child, "B%d", i + 1);
    snprintf(h->parent, sizeof h->parent, "B%d", parent[i]);
    h->type = type[i];
    h->D0[0] = h->D0[4] = h->D0[8] = 1.0;
    if (h->type == FMB_HINGE_FREE)
      for (int k = 0; k < 6; k++)
        snprintf(h->coord[k], sizeof h->coord[k], "c%d_%d", i + 1, k);
    else if (h->type != FMB_HINGE_FIXED)
      snprintf(h->coord[0], sizeof h->coord[0], "q%d", i + 1);
  }
  return sp;
}

fmb_model_spec *fmb_model_spec_chain(int n_links, fmb_modal *md) {
  if (n_links < 0 || n_links > 100000)
    return NULL;
  int n = n_links + 1, *parent = malloc(sizeof(int) * (size_t)n);
  fmb_hinge_type *type = malloc(sizeof(fmb_hinge_type) * (size_t)n);
  char label[64];
  snprintf(label, sizeof label, "(generated chain of %d links)", n_links);
  fmb_model_spec *sp = NULL;
  if (parent && type) {
    for (int i = 0; i < n; i++)
      parent[i] = i, type[i] = i ? FMB_HINGE_REVOLUTE : FMB_HINGE_FREE;
    sp = fmb_model_spec_tree(n, parent, type, label);
  }
  free(parent), free(type);
  if (!sp)
    return NULL;
  /* the base's coordinates by their conventional names; axes alternating by D0 = P1 */
  static const char *c6[6] = {"x1", "y1", "z1", "alpha1", "beta1", "gamma1"};
  const double P1[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0};
  for (int k = 0; k < 6; k++)
    snprintf(sp->hinges[0].coord[k], sizeof sp->hinges[0].coord[k], "%s", c6[k]);
  for (int i = 0; i < n; i++) {
    fmb_body_spec *b = &sp->bodies[i];
    fmb_hinge_spec *h = &sp->hinges[i];
    b->mass = i ? 1.0 : 50.0;
    b->inertia[0] = b->inertia[4] = i ? 0.1 : 5.0;
    b->inertia[8] = i ? 0.02 : 5.0;
    if (i == 0)
      continue;
    memcpy(h->D0, P1, sizeof P1);
    if (md) {
      b->modal = fmb_modal_ref(md); /* floating frame at the hinge */
      h->p[2] = 0.5;
    } else {
      h->p[2] = i > 1 ? 0.25 : 0.5;
      h->a[2] = 0.25;
    }
  }
  return sp;
}

fmb_modal *fmb_modal_chain_link(int s) {
  if (s < 1 || s > FMB_CHAIN_LINK_MAX_MODES)
    return NULL;
  fmb_modal *md = fmb_modal_alloc(10, s);
  if (!md || fmb_modal_alloc_attachments(md, 1) != FMB_OK) {
    fmb_modal_free(md);
    return NULL;
  }
  for (int k = 0; k < 10; k++) {
    md->node_mass[k] = 0.1;
    md->node_pos[3 * k] = k % 2 ? 0.02 : -0.02;
    md->node_pos[3 * k + 2] = 0.05 * (k + 1);
    for (int i = 0; i < s; i++) {
      double z = 0.1 * (k + 1), sh = pow(z, i + 2) / sqrt(0.1 * 10);
      md->phi[(size_t)k * 3 * s + s + i] = sh;   /* y bending */
      md->phi[(size_t)k * 3 * s + i] = 0.5 * sh; /* x bending */
    }
  }
  md->attach_point[2] = 0.5;
  for (int i = 0; i < s; i++) {
    md->freq_hz[i] = 2.0 * (i + 1);
    md->attach_phi_t[s + i] = md->phi[(size_t)9 * 3 * s + s + i];
    md->attach_phi_t[i] = md->phi[(size_t)9 * 3 * s + i];
    md->attach_phi_r[i] = -2.0 * md->attach_phi_t[s + i]; /* small rotations at the tip */
    md->attach_phi_r[s + i] = 2.0 * md->attach_phi_t[i];
  }
  return md;
}

fmb_modal *fmb_modal_synthetic_wing(int n_nodes, int n_modes, unsigned long long *rng) {
  int N = n_nodes, s = n_modes;
  fmb_modal *md = N > 0 && s > 0 ? fmb_modal_alloc(N, s) : NULL;
  if (!md)
    return NULL;
  for (int k = 0; k < N; k++) {
    md->node_mass[k] = 30.0 / N;
    for (int q = 0; q < 3; q++) {
      *rng = *rng * 6364136223846793005ull + 1442695040888963407ull;
      md->node_pos[3 * k + q] = (double)(*rng >> 11) / 9007199254740992.0 * (q == 2 ? 8 : 1);
    }
    for (int q = 0; q < 3 * s; q++) {
      *rng = *rng * 6364136223846793005ull + 1442695040888963407ull;
      md->phi[(size_t)k * 3 * s + q] = ((double)(*rng >> 11) / 9007199254740992.0 - 0.5) * 0.1;
    }
  }
  for (int i = 0; i < s; i++)
    md->freq_hz[i] = 0.5 * (i + 1);
  return md;
}

void fmb_model_spec_free(fmb_model_spec *spec) {
  if (!spec)
    return;
  for (int i = 0; spec->bodies && i < spec->n_bodies; i++)
    fmb_modal_free(spec->bodies[i].modal); /* the spec's reference */
  free(spec->bodies);
  free(spec->hinges);
  free(spec->geoms);
  free(spec->sources);
  free(spec->warnings);
  free(spec->actuators);
  free(spec);
}

/* The digits of a name ("B10p" -> "10"), or the whole name if it has none. */
static void name_digits(const char *name, char *out, size_t outsz) {
  size_t k = 0;
  for (const char *s = name; *s && k + 1 < outsz; s++)
    if (isdigit((unsigned char)*s))
      out[k++] = *s;
  out[k] = '\0';
  if (!k)
    snprintf(out, outsz, "%s", name);
}

void fmbi_spec_default_coords(fmb_hinge_spec *h) {
  static const char *const base[6] = {"x", "y", "z", "alpha", "beta", "gamma"};
  char digits[FMB_NAME_MAX];
  if (h->type == FMB_HINGE_FREE) {
    name_digits(h->child, digits, sizeof digits);
    for (int i = 0; i < 6; i++)
      snprintf(h->coord[i], FMB_NAME_MAX, "%s%.40s", base[i], digits);
  } else if (h->type == FMB_HINGE_REVOLUTE || h->type == FMB_HINGE_PRISMATIC) {
    name_digits(h->name, digits, sizeof digits);
    snprintf(h->coord[0], FMB_NAME_MAX, "%c%.46s", h->type == FMB_HINGE_PRISMATIC ? 's' : 'q',
             digits);
  }
}

void fmbi_spec_default_name(fmb_model_spec *spec, const char *path) {
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  snprintf(spec->name, sizeof spec->name, "%.*s", (int)strcspn(base, "."), base);
  for (char *c = spec->name; *c; c++)
    if ((unsigned char)*c < 0x20 || *c == 0x7f)
      *c = '_';
}
