/* The mesh of a structure through the Gmsh API (gmshc.h): open the .geo, .msh or .step file,
 * mesh it (geo, step) with the structure file's element size and order, then read the nodes
 * and, group by group, the elements of every physical group the structure file names. A
 * group named in the file but missing in the mesh is a located error listing the mesh's
 * groups; a mesh group the file does not name, or an element type the group's role has no
 * element for, is an error too. Only nodes of named groups are kept, renumbered densely.
 * Before a geometry is meshed its node count is estimated and more than FE_MAX_NODES refused.
 * Gmsh is loaded at the first mesh (gmsh_api.h), not linked, and runs in a child process
 * (gmsh_sandbox.c: fe_gmsh_load); fe_gmsh_mesh_here is the child's work. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gmsh_api.h"
#include "gmsh_sandbox.h"
#include "structure.h"
#include "util/suggest.h"

typedef struct pgroup {
  int dim, tag;
  char name[FE_SNAME];
} pgroup;

typedef struct gmsh_ctx {
  const fe_structure *s;
  const fe_gmsh_api *g; /* the loaded Gmsh API */
  fmb_error *err;
  int n_pg;
  pgroup *pg;
  size_t max_tag;
  int *node_of_tag; /* [max_tag + 1] dense node index, -1 unused */
} gmsh_ctx;

static fmb_status gmsh_fail(gmsh_ctx *c, const char *what) {
  char *msg = NULL;
  int ierr = 0;
  c->g->LoggerGetLastError(&msg, &ierr);
  fmb_status st = fmb_errorf(c->err, FMB_ERR_INPUT, c->s->file, c->s->mesh_line, "mesh",
                             "Gmsh could not %s '%s'%s%s", what, c->s->mesh_file,
                             msg && msg[0] ? ": " : "", msg ? msg : "");
  c->g->Free(msg);
  return st;
}

/* Open the source (geo, msh, step), already checked (gmsh_script.c) */
static fmb_status gmsh_open(gmsh_ctx *c) {
  int ierr = 0;
  c->g->OptionSetNumber("General.Terminal", 0, &ierr);
  c->g->OptionSetNumber("General.Verbosity", 1, &ierr);
  c->g->Open(c->s->mesh_file, &ierr);
  return ierr ? gmsh_fail(c, "read") : FMB_OK;
}

/* ---------------------------------------------------------------------------------------
 * The node count before meshing. From the entities' bounding boxes at element size h:
 * 1.15 A / h^2 on a surface (equilateral triangles of side h: two per node), L / h on a
 * curve, 1.5 V / h^3 in a volume. Above FE_PROBE_FROM the geometry is meshed twice, coarsely
 * (about 2000 and 8000 nodes), and each entity's count extrapolated: as (h_probe / h)^dim
 * where it grew with the finer probe, unchanged where it did not (a transfinite curve or
 * surface, sized by its node counts rather than by h).
 * ------------------------------------------------------------------------------------- */

#define FE_PROBE_FROM 1e5
#define FE_PROBE_NODES 2000.0

typedef struct ent_count {
  int dim, tag;
  double n1, n2; /* nodes inside the entity at the probes' sizes h1, h2 = h1 / 2 */
} ent_count;

static double bbox_nodes(gmsh_ctx *c, const int *dt, size_t n, double h) {
  double nodes = 0;
  for (size_t i = 0; i < n; i++) {
    int d = dt[2 * i], ierr = 0;
    double b[6] = {0, 0, 0, 0, 0, 0}, e[3];
    if (d < 1)
      continue;
    c->g->ModelGetBoundingBox(d, dt[2 * i + 1], b, b + 1, b + 2, b + 3, b + 4, b + 5, &ierr);
    for (int k = 0; k < 3; k++)
      e[k] = ierr || !(b[k + 3] - b[k] < 1e300) ? 0.0 : b[k + 3] - b[k];
    for (int k = 0; k < 2; k++) /* sorted, largest first */
      for (int j = 0; j < 2 - k; j++)
        if (e[j] < e[j + 1]) {
          double t = e[j];
          e[j] = e[j + 1], e[j + 1] = t;
        }
    if (d == 1)
      nodes += sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) / h;
    else if (d == 2)
      nodes += 1.15 * e[0] * e[1] / (h * h);
    else
      nodes += 1.5 * e[0] * e[1] * e[2] / (h * h * h);
  }
  return nodes;
}

static double probed_nodes(const ent_count *e, size_t n, double h2, double h) {
  double nodes = 0;
  for (size_t i = 0; i < n; i++)
    nodes += e[i].dim >= 1 && e[i].n2 > 1.2 * e[i].n1 ? e[i].n2 * pow(h2 / h, e[i].dim) : e[i].n2;
  return nodes;
}

/* The geometry meshed at size hp; each entity's own nodes into n1 (which 0) or n2 */
static fmb_status probe(gmsh_ctx *c, int dim, double hp, ent_count *e, size_t n, int which) {
  int ierr = 0;
  c->g->OptionSetNumber("Mesh.CharacteristicLengthMax", hp, &ierr);
  c->g->ModelMeshGenerate(dim, &ierr);
  if (ierr)
    return gmsh_fail(c, "mesh");
  for (size_t i = 0; i < n; i++) {
    size_t *tags = NULL, nt = 0, nx = 0, np = 0;
    double *xyz = NULL, *par = NULL;
    c->g->ModelMeshGetNodes(&tags, &nt, &xyz, &nx, &par, &np, e[i].dim, e[i].tag, 0, 0, &ierr);
    c->g->Free(tags), c->g->Free(xyz), c->g->Free(par);
    *(which ? &e[i].n2 : &e[i].n1) = (double)nt;
  }
  c->g->ModelMeshClear(NULL, 0, &ierr);
  return FMB_OK;
}

/* The estimate at the structure's mesh_size into *nodes; more than FE_MAX_NODES refused */
static fmb_status estimate_nodes(gmsh_ctx *c, int dim, double *nodes) {
  const fe_structure *s = c->s;
  int *dt = NULL, ierr = 0;
  size_t n = 0;
  c->g->ModelGetEntities(&dt, &n, -1, &ierr);
  n /= 2;
  double h = s->mesh_size, h1 = h, h2 = 0;
  *nodes = bbox_nodes(c, dt, n, h);
  ent_count *e = NULL;
  fmb_status st = FMB_OK;
  if (*nodes > FE_PROBE_FROM) {
    for (int k = 0; k < 400 && bbox_nodes(c, dt, n, h1) > FE_PROBE_NODES; k++)
      h1 *= 1.5;
    h2 = h1 / 2;
    e = calloc(n ? n : 1, sizeof *e);
    if (!e)
      st = fmb_errorf(c->err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
    for (size_t i = 0; e && i < n; i++)
      e[i].dim = dt[2 * i], e[i].tag = dt[2 * i + 1];
    if (!st && !(st = probe(c, dim, h1, e, n, 0)) && !(st = probe(c, dim, h2, e, n, 1)))
      *nodes = probed_nodes(e, n, h2, h);
  }
  if (!st && *nodes > FE_MAX_NODES) {
    /* the smallest size within the limit, by bisection of log h (the count falls with h) */
    double lo = log(h), hi = log(h2 > h ? h2 : h * 1e6);
    for (int k = 0; k < 80; k++) {
      double mid = 0.5 * (lo + hi);
      double nm = e ? probed_nodes(e, n, h2, exp(mid)) : bbox_nodes(c, dt, n, exp(mid));
      *(nm > FE_MAX_NODES ? &lo : &hi) = mid;
    }
    char how[160] = "from the bounding boxes of its entities";
    if (e)
      snprintf(how, sizeof how,
               "from meshes at %.3g m and %.3g m, extrapolated as 1/h^2 over "
               "surfaces and 1/h along curves",
               h1, h2);
    st = fmb_errorf(c->err, FMB_ERR_INPUT, s->file, s->size_line ? s->size_line : s->mesh_line,
                    "mesh_size",
                    "mesh_size %g m would mesh '%s' into about %.3g nodes (%s): more than the "
                    "4e6 nodes a structure may have, as for the plate tool; use a mesh_size of "
                    "at least %.3g m",
                    h, s->mesh_file, *nodes, how, exp(hi));
  }
  c->g->Free(dt);
  free(e);
  return st;
}

/* Mesh the geometry (geo, step) with the element size, order and recombination asked, once the
 * estimate is within the limit and reported */
static fmb_status gmsh_mesh(gmsh_ctx *c, fe_gmsh_report_fn report, void *ctx) {
  const fe_structure *s = c->s;
  int ierr = 0;
  if (s->mesh_kind == 1) {
    if (report)
      report(ctx, 0);
    return FMB_OK;
  }
  c->g->OptionSetNumber("Mesh.ElementOrder", s->element_order, &ierr);
  if (s->recombine)
    c->g->OptionSetNumber("Mesh.RecombineAll", 1, &ierr);
  int *dt = NULL;
  size_t n = 0;
  c->g->ModelGetEntities(&dt, &n, 3, &ierr);
  c->g->Free(dt);
  int dim = n ? 3 : 2;
  double nodes = 0;
  fmb_status st = estimate_nodes(c, dim, &nodes);
  if (st)
    return st;
  if (report)
    report(ctx, nodes);
  c->g->OptionSetNumber("Mesh.CharacteristicLengthMax", s->mesh_size, &ierr);
  c->g->ModelMeshGenerate(dim, &ierr);
  if (ierr)
    return gmsh_fail(c, "mesh");
  return FMB_OK;
}

/* Groups given by entities (structure file `entities:`) become physical groups of their name,
 * so that the rest reads them like the mesh's own; a tag the model lacks is a located error */
static fmb_status entity_groups(gmsh_ctx *c) {
  const fe_structure *s = c->s;
  for (int g = 0; g < s->n_groups; g++) {
    const fe_sgroup *gr = &s->groups[g];
    if (!gr->n_ent)
      continue;
    int *dt = NULL, ierr = 0, *tags = NULL;
    size_t n = 0, nt = 0;
    c->g->ModelGetEntities(&dt, &n, gr->ent_dim, &ierr);
    tags = malloc(sizeof(int) * (n / 2 + (size_t)FE_MAXENT + 1));
    fmb_status st = tags ? FMB_OK : fmb_errorf(c->err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
    for (size_t i = 0; !st && gr->n_ent < 0 && i < n / 2; i++)
      tags[nt++] = dt[2 * i + 1];
    for (int k = 0; !st && k < gr->n_ent; k++) {
      int found = 0;
      for (size_t i = 0; i < n / 2; i++)
        found |= dt[2 * i + 1] == gr->ent_tag[k];
      if (!found)
        st = fmb_errorf(c->err, FMB_ERR_INPUT, s->file, gr->ent_line, gr->name,
                        "entities: the model has no entity of dimension %d with tag %d (it has "
                        "%zu of that dimension)",
                        gr->ent_dim, gr->ent_tag[k], n / 2);
      tags[nt++] = gr->ent_tag[k];
    }
    if (!st && nt == 0)
      st = fmb_errorf(c->err, FMB_ERR_INPUT, s->file, gr->ent_line, gr->name,
                      "entities: the model has no entity of dimension %d", gr->ent_dim);
    if (!st) {
      int tag = c->g->ModelAddPhysicalGroup(gr->ent_dim, tags, nt, -1, &ierr);
      c->g->ModelSetPhysicalName(gr->ent_dim, tag, gr->name, &ierr);
    }
    c->g->Free(dt);
    free(tags);
    if (st)
      return st;
  }
  return FMB_OK;
}

static fmb_status read_pgroups(gmsh_ctx *c) {
  int *dt = NULL, ierr = 0;
  size_t n = 0;
  c->g->ModelGetPhysicalGroups(&dt, &n, -1, &ierr);
  c->n_pg = (int)(n / 2);
  c->pg = calloc((size_t)(c->n_pg ? c->n_pg : 1), sizeof *c->pg);
  if (!c->pg) {
    c->g->Free(dt);
    return fmb_errorf(c->err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
  }
  for (int i = 0; i < c->n_pg; i++) {
    char *name = NULL;
    c->pg[i].dim = dt[2 * i], c->pg[i].tag = dt[2 * i + 1];
    c->g->ModelGetPhysicalName(c->pg[i].dim, c->pg[i].tag, &name, &ierr);
    if (name && name[0])
      snprintf(c->pg[i].name, sizeof c->pg[i].name, "%s", name);
    else /* an unnamed group is known by its dimension and tag */
      snprintf(c->pg[i].name, sizeof c->pg[i].name, "%d:%d", c->pg[i].dim, c->pg[i].tag);
    c->g->Free(name);
  }
  c->g->Free(dt);
  return FMB_OK;
}

static const char *pg_name(int i, void *user) {
  const gmsh_ctx *c = user;
  return i < c->n_pg ? c->pg[i].name : NULL;
}

static int find_pg(const gmsh_ctx *c, const char *name) {
  for (int i = 0; i < c->n_pg; i++)
    if (strcmp(c->pg[i].name, name) == 0)
      return i;
  return -1;
}

/* Every group of the structure file is in the mesh; every mesh group is in the file */
static fmb_status match_groups(gmsh_ctx *c, int *gpg) {
  const fe_structure *s = c->s;
  char list[1024] = "";
  for (int i = 0; i < c->n_pg; i++) {
    size_t l = strlen(list);
    snprintf(list + l, sizeof list - l, "%s%s (dim %d)", i ? ", " : "", c->pg[i].name,
             c->pg[i].dim);
  }
  for (int g = 0; g < s->n_groups; g++) {
    gpg[g] = find_pg(c, s->groups[g].name);
    if (gpg[g] >= 0)
      continue;
    const char *guess = fmb_suggest(s->groups[g].name, pg_name, c);
    char hint[FE_SNAME + 32] = "";
    if (guess)
      snprintf(hint, sizeof hint, " (did you mean '%s'?)", guess);
    return fmb_errorf(c->err, FMB_ERR_INPUT, s->file, s->groups[g].line, "groups",
                      "group '%s' is not a physical group of the mesh '%s'%s; the mesh has: %s",
                      s->groups[g].name, s->mesh_file, hint, list[0] ? list : "no groups");
  }
  for (int i = 0; i < c->n_pg; i++) {
    int named = 0;
    for (int g = 0; g < s->n_groups; g++)
      named |= gpg[g] == i;
    if (!named && c->pg[i].dim >= 1)
      return fmb_errorf(c->err, FMB_ERR_INPUT, s->file, 0, "groups",
                        "the mesh's physical group '%s' (dimension %d) has no properties in the "
                        "structure file: give it a role under groups (shell, beam, ...)",
                        c->pg[i].name, c->pg[i].dim);
  }
  return FMB_OK;
}

/* Every node of the mesh: tag -> raw index, coordinates */
static fmb_status read_nodes(gmsh_ctx *c, fe_mesh *m, size_t **tags, size_t *nt) {
  double *xyz = NULL, *par = NULL;
  size_t nx = 0, np = 0;
  int ierr = 0;
  c->g->ModelMeshGetNodes(tags, nt, &xyz, &nx, &par, &np, -1, -1, 0, 0, &ierr);
  c->g->Free(par);
  if (ierr || *nt == 0) {
    c->g->Free(xyz);
    return fmb_errorf(c->err, FMB_ERR_INPUT, c->s->file, c->s->mesh_line, "mesh",
                      "the mesh '%s' has no nodes", c->s->mesh_file);
  }
  if ((double)*nt > FE_MAX_NODES) {
    c->g->Free(xyz);
    return fmb_errorf(c->err, FMB_ERR_INPUT, c->s->file, c->s->mesh_line, "mesh",
                      "the mesh '%s' has %zu nodes: more than the 4e6 a structure may have, as "
                      "for the plate tool",
                      c->s->mesh_file, *nt);
  }
  c->max_tag = 0;
  for (size_t i = 0; i < *nt; i++)
    c->max_tag = (*tags)[i] > c->max_tag ? (*tags)[i] : c->max_tag;
  if (c->max_tag > 16 * *nt + 1000000) { /* the tag table below is sized by the largest tag */
    c->g->Free(xyz);
    return fmb_errorf(c->err, FMB_ERR_INPUT, c->s->file, c->s->mesh_line, "mesh",
                      "the mesh '%s' numbers its %zu nodes up to %zu: number them densely",
                      c->s->mesh_file, *nt, c->max_tag);
  }
  c->node_of_tag = malloc(sizeof(int) * (c->max_tag + 1));
  m->x = malloc(sizeof(double) * 3 * *nt);
  if (!c->node_of_tag || !m->x) {
    c->g->Free(xyz);
    return fmb_errorf(c->err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory for %zu nodes", *nt);
  }
  for (size_t i = 0; i <= c->max_tag; i++)
    c->node_of_tag[i] = -1;
  for (size_t i = 0; i < *nt; i++) {
    c->node_of_tag[(*tags)[i]] = (int)i; /* raw index for now */
    memcpy(m->x + 3 * i, xyz + 3 * i, sizeof(double) * 3);
  }
  m->n_nodes = (int)*nt;
  c->g->Free(xyz);
  return FMB_OK;
}

/* Element types: Gmsh 1 (2-node line), 2 (3-node triangle), 3 (4-node quadrangle), 15 (point) */
static int nodes_of_type(int type) {
  return type == 1 ? 2 : type == 2 ? 3 : type == 3 ? 4 : type == 15 ? 1 : 0;
}

static fmb_status type_error(gmsh_ctx *c, const fe_sgroup *g, int type, const char *why) {
  char *ename = NULL;
  int dim = 0, order = 0, nn = 0, npn = 0, ierr = 0;
  double *lc = NULL;
  size_t nlc = 0;
  c->g->ModelMeshGetElementProperties(type, &ename, &dim, &order, &nn, &lc, &nlc, &npn, &ierr);
  fmb_status st = fmb_errorf(c->err, FMB_ERR_INPUT, c->s->file, g->line, g->name,
                             "the mesh gives group '%s' elements of type %s (Gmsh type %d), %s",
                             g->name, ename ? ename : "?", type, why);
  c->g->Free(ename), c->g->Free(lc);
  return st;
}

static int grow_elements(fe_mesh *m, int *cap, size_t more) {
  if ((size_t)m->n_el + more <= (size_t)*cap)
    return 0;
  size_t nc = 2 * ((size_t)m->n_el + more) + 64;
  int *t = realloc(m->el_type, sizeof(int) * nc), *n = NULL, *g = NULL;
  if (t)
    m->el_type = t, n = realloc(m->el_nodes, sizeof(int) * 4 * nc);
  if (n)
    m->el_nodes = n, g = realloc(m->el_group, sizeof(int) * nc);
  if (!g)
    return -1;
  m->el_group = g;
  *cap = (int)nc;
  return 0;
}

/* The elements of one entity of group gi: shells (tri3, quad4) or beams (line2) as the group's
 * role asks; lines, faces or points of a node-set group carry no element */
static fmb_status entity_elements(gmsh_ctx *c, fe_mesh *m, int gi, int dim, int tag, int *cap,
                                  unsigned char *used) {
  const fe_sgroup *g = &c->s->groups[gi];
  int *types = NULL, ierr = 0;
  size_t ntypes = 0, **etags = NULL, *etags_n = NULL, etags_nn = 0, **ntags = NULL, *ntags_n = NULL,
         ntags_nn = 0;
  c->g->ModelMeshGetElements(&types, &ntypes, &etags, &etags_n, &etags_nn, &ntags, &ntags_n,
                             &ntags_nn, dim, tag, &ierr);
  fmb_status st = FMB_OK;
  for (size_t t = 0; t < ntypes && !st; t++) {
    int nn = nodes_of_type(types[t]);
    int elem = (g->shell && (types[t] == 2 || types[t] == 3)) || (g->beam && types[t] == 1);
    if (nn == 0)
      st = type_error(c, g, types[t],
                      "which the element library has no element for (linear "
                      "shells, beams and points only)");
    else if ((g->shell && types[t] == 1) || (g->beam && (types[t] == 2 || types[t] == 3)))
      st = type_error(c, g, types[t],
                      g->shell ? "but a shell takes faces" : "but a beam takes lines");
    size_t ne = nn ? ntags_n[t] / (size_t)nn : 0;
    if (!st && elem && grow_elements(m, cap, ne))
      st = fmb_errorf(c->err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory for the elements");
    for (size_t e = 0; e < ne && !st; e++) {
      int *en = elem ? m->el_nodes + 4 * (size_t)m->n_el : NULL;
      for (int k = 0; k < nn; k++) {
        size_t nt = ntags[t][e * (size_t)nn + (size_t)k];
        int raw = nt <= c->max_tag ? c->node_of_tag[nt] : -1;
        if (raw < 0)
          return fmb_errorf(c->err, FMB_ERR_INPUT, c->s->file, g->line, g->name,
                            "the mesh's element refers to node %zu, which it does not have", nt);
        used[raw] = 1;
        if (en)
          en[k] = raw;
      }
      if (en) {
        if (nn == 3)
          en[3] = -1;
        m->el_type[m->n_el] = nn;
        m->el_group[m->n_el++] = gi;
      }
    }
  }
  for (size_t t = 0; t < ntypes; t++)
    c->g->Free(etags[t]), c->g->Free(ntags[t]);
  c->g->Free(types), c->g->Free(etags), c->g->Free(etags_n), c->g->Free(ntags), c->g->Free(ntags_n);
  return st;
}

/* Group gi (physical group pg): its elements, its nodes (raw indices into gnode), used */
static fmb_status group_mesh(gmsh_ctx *c, fe_mesh *m, int gi, const pgroup *pg, int *cap, int *gcap,
                             unsigned char *used) {
  const fe_sgroup *g = &c->s->groups[gi];
  if ((g->shell && pg->dim != 2) || (g->beam && pg->dim != 1))
    return fmb_errorf(c->err, FMB_ERR_INPUT, c->s->file, g->line, g->name,
                      "group '%s' is a %s but its physical group has dimension %d", g->name,
                      g->shell ? "shell (dimension 2)" : "beam (dimension 1)", pg->dim);
  int *ents = NULL, ierr = 0;
  size_t ne = 0;
  c->g->ModelGetEntitiesForPhysicalGroup(pg->dim, pg->tag, &ents, &ne, &ierr);
  fmb_status st = FMB_OK;
  for (size_t e = 0; e < ne && !st; e++)
    st = entity_elements(c, m, gi, pg->dim, ents[e], cap, used);
  c->g->Free(ents);
  if (st)
    return st;
  size_t *nt = NULL, nn = 0, nc = 0;
  double *xyz = NULL;
  c->g->ModelMeshGetNodesForPhysicalGroup(pg->dim, pg->tag, &nt, &nn, &xyz, &nc, &ierr);
  c->g->Free(xyz);
  int base = m->gnode_ptr[gi];
  if ((size_t)base + nn > (size_t)*gcap) {
    size_t ncap = 2 * ((size_t)base + nn) + 64;
    int *q = realloc(m->gnode, sizeof(int) * ncap);
    if (!q) {
      c->g->Free(nt);
      return fmb_errorf(c->err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
    }
    m->gnode = q, *gcap = (int)ncap;
  }
  int k = 0;
  for (size_t i = 0; i < nn; i++)
    if (nt[i] <= c->max_tag && c->node_of_tag[nt[i]] >= 0) {
      m->gnode[base + k++] = c->node_of_tag[nt[i]];
      used[c->node_of_tag[nt[i]]] = 1;
    }
  c->g->Free(nt);
  m->gnode_ptr[gi + 1] = base + k;
  if (k == 0)
    return fmb_errorf(c->err, FMB_ERR_INPUT, c->s->file, g->line, g->name,
                      "group '%s' has no mesh nodes", g->name);
  return FMB_OK;
}

/* Keep the used nodes only, renumbered in their order */
static void compact_nodes(fe_mesh *m, const unsigned char *used) {
  int *map = malloc(sizeof(int) * (size_t)m->n_nodes), n = 0;
  if (!map)
    return;
  for (int i = 0; i < m->n_nodes; i++) {
    map[i] = used[i] ? n : -1;
    if (used[i]) {
      memmove(m->x + 3 * (size_t)n, m->x + 3 * (size_t)i, sizeof(double) * 3);
      n++;
    }
  }
  for (int e = 0; e < m->n_el; e++)
    for (int k = 0; k < m->el_type[e]; k++)
      m->el_nodes[4 * e + k] = map[m->el_nodes[4 * e + k]];
  m->n_nodes = n;
  free(map);
}

static fmb_status load_groups(gmsh_ctx *c, fe_mesh *m) {
  const fe_structure *s = c->s;
  size_t *tags = NULL, nt = 0;
  fmb_status st = read_nodes(c, m, &tags, &nt);
  c->g->Free(tags);
  if (st)
    return st;
  int *gpg = malloc(sizeof(int) * (size_t)s->n_groups);
  unsigned char *used = calloc((size_t)m->n_nodes, 1);
  m->gnode_ptr = calloc((size_t)s->n_groups + 1, sizeof(int));
  if (!gpg || !used || !m->gnode_ptr)
    st = fmb_errorf(c->err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
  if (!st)
    st = match_groups(c, gpg);
  int cap = 0, gcap = 0;
  for (int g = 0; g < s->n_groups && !st; g++)
    st = group_mesh(c, m, g, &c->pg[gpg[g]], &cap, &gcap, used);
  if (!st) {
    int *map = malloc(sizeof(int) * (size_t)m->n_nodes), n = 0;
    if (!map)
      st = fmb_errorf(c->err, FMB_ERR_NOMEM, NULL, 0, "", "out of memory");
    for (int i = 0; map && i < m->n_nodes; i++)
      map[i] = used[i] ? n++ : -1;
    for (int q = 0; map && q < m->gnode_ptr[s->n_groups]; q++)
      m->gnode[q] = map[m->gnode[q]];
    free(map);
    if (!st)
      compact_nodes(m, used);
  }
  free(gpg), free(used);
  return st;
}

fmb_status fe_gmsh_mesh_here(const fe_structure *s, fe_mesh *m, fe_gmsh_report_fn report, void *ctx,
                             fmb_error *err) {
  memset(m, 0, sizeof *m);
  gmsh_ctx c;
  memset(&c, 0, sizeof c);
  c.s = s, c.err = err;
  if (!(c.g = fe_gmsh_api_get(s->file, s->mesh_line, err)))
    return err->status;
  int ierr = 0;
  c.g->Initialize(0, NULL, 0, &ierr);
  if (ierr)
    return fmb_errorf(err, FMB_ERR_INPUT, s->file, s->mesh_line, "mesh", "Gmsh did not start");
  fmb_status st = gmsh_open(&c);
  if (!st)
    st = gmsh_mesh(&c, report, ctx);
  if (!st)
    st = entity_groups(&c);
  if (!st)
    st = read_pgroups(&c);
  if (!st)
    st = load_groups(&c, m);
  c.g->Finalize(&ierr);
  free(c.pg), free(c.node_of_tag);
  if (st)
    fe_mesh_free(m);
  return st;
}

fmb_status fe_gmsh_load(const fe_structure *s, fe_mesh *m, fmb_error *err) {
  memset(m, 0, sizeof *m);
  fmb_status st = fe_gmsh_check_source(s, err);
  return st ? st : fe_gmsh_sandboxed(s, m, err);
}

void fe_mesh_free(fe_mesh *m) {
  free(m->x), free(m->el_type), free(m->el_nodes), free(m->el_group), free(m->gnode_ptr),
      free(m->gnode);
  memset(m, 0, sizeof *m);
}
