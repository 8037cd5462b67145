/* Collision geometry: support functions of convex shapes, GJK distance between
 * separated shapes, libccd (MPR or GJK + EPA) for the penetration of intersecting ones.
 *
 * Spheres and capsules are handled as a core (a point, a segment) plus a radius margin, as
 * in Bullet and FCL: GJK on the cores gives the exact distance d_core, and whenever
 * d_core > 0 the shapes' distance is d_core - r_a - r_b, exact even when that is negative
 * (a shallow penetration, the usual case in a contact). libccd is needed only when the cores
 * themselves overlap, and for polytope-polytope penetration (box, cylinder, cone, hull). */
#include <ccd/ccd.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexmb/collision.h"
#include "util/vec3.h"
#include "util/errors.h"

static const char *const kind_names[] = {"sphere", "box", "capsule", "cylinder", "cone", "hull"};

const char *fmb_shape_kind_name(fmb_shape_kind k) {
  return (k >= 0 && k <= FMB_SHAPE_HULL) ? kind_names[k] : "?";
}

int fmb_shape_kind_parse(const char *name) {
  for (int k = 0; k <= FMB_SHAPE_HULL; k++)
    if (!strcmp(name, kind_names[k]))
      return k;
  return -1;
}

void fmb_ccd_options_default(fmb_ccd_options *o) {
  o->method = FMB_CCD_MPR;
  o->use_margins = 1;
  o->tolerance = 1e-9;
  o->max_iterations = 200;
}

static fmb_status shape_fail(fmb_error *err, const fmb_shape *s, const char *msg) {
  return fmb_errorf(err, FMB_ERR_INPUT, NULL, 0, s->name, "%s %s", fmb_shape_kind_name(s->kind),
                    msg);
}

static int finite_pos(double x) {
  return isfinite(x) && x > 0;
}

fmb_status fmb_shape_validate(const fmb_shape *s, fmb_error *err) {
  for (int k = 0; k < 3; k++)
    if (!isfinite(s->pos[k]))
      return shape_fail(err, s, "position must be finite");
  /* R^T R = E to 1e-9 and det R = +1 */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double dot = s->R[i] * s->R[j] + s->R[3 + i] * s->R[3 + j] + s->R[6 + i] * s->R[6 + j];
      if (!(fabs(dot - (i == j)) < 1e-9))
        return shape_fail(err, s, "rotation is not orthonormal");
    }
  double c[3], col0[3] = {s->R[0], s->R[3], s->R[6]}, col1[3] = {s->R[1], s->R[4], s->R[7]},
               col2[3] = {s->R[2], s->R[5], s->R[8]};
  v3_cross(c, col0, col1);
  if (v3_dot(c, col2) < 0)
    return shape_fail(err, s, "rotation is a reflection (det = -1)");
  switch (s->kind) {
  case FMB_SHAPE_SPHERE:
    return finite_pos(s->radius) ? FMB_OK : shape_fail(err, s, "radius must be finite and > 0");
  case FMB_SHAPE_BOX:
    for (int k = 0; k < 3; k++)
      if (!finite_pos(s->half[k]))
        return shape_fail(err, s, "half extents must be finite and > 0");
    return FMB_OK;
  case FMB_SHAPE_CAPSULE:
  case FMB_SHAPE_CYLINDER:
    if (!finite_pos(s->radius) || !finite_pos(s->half_length))
      return shape_fail(err, s, "radius and length must be finite and > 0");
    return FMB_OK;
  case FMB_SHAPE_CONE:
    if (!finite_pos(s->radius) || !finite_pos(s->half_length) || !isfinite(s->radius2) ||
        s->radius2 < 0)
      return shape_fail(err, s, "radius and height must be finite and > 0, top radius >= 0");
    return FMB_OK;
  case FMB_SHAPE_HULL:
    if (s->n_points < 1 || s->n_points > FMB_HULL_MAX_POINTS)
      return shape_fail(err, s, "needs 1 to 64 points");
    for (int i = 0; i < s->n_points; i++)
      for (int k = 0; k < 3; k++)
        if (!isfinite(s->points[i][k]))
          return shape_fail(err, s, "points must be finite");
    return FMB_OK;
  }
  return shape_fail(err, s, "unknown shape kind");
}

void fmb_shape_place(const fmb_shape *s, const double bp[3], const double bA[9],
                     fmb_placed_shape *out) {
  double off[3];
  out->shape = s;
  m3_mulv(off, bA, s->pos);
  v3_add(out->pos, bp, off);
  m3_mul(out->R, bA, s->R);
}

static double margin(const fmb_shape *s) {
  return (s->kind == FMB_SHAPE_SPHERE || s->kind == FMB_SHAPE_CAPSULE) ? s->radius : 0.0;
}

static double sgn(double x) {
  return x < 0 ? -1.0 : 1.0;
}

/* Support of the disk of radius r at height z (shape frame) in direction d. */
static void disk_support(const double d[3], double r, double z, double out[3]) {
  double rho = sqrt(d[0] * d[0] + d[1] * d[1]);
  if (rho > 0) {
    out[0] = r * d[0] / rho;
    out[1] = r * d[1] / rho;
  } else {
    out[0] = r;
    out[1] = 0;
  }
  out[2] = z;
}

/* Support in the shape frame; with core = 1, spheres and capsules lose their radius. */
static void local_support(const fmb_shape *s, const double d[3], int core, double out[3]) {
  switch (s->kind) {
  case FMB_SHAPE_SPHERE:
    v3_set(out, 0, 0, 0);
    break;
  case FMB_SHAPE_BOX:
    for (int k = 0; k < 3; k++)
      out[k] = sgn(d[k]) * s->half[k];
    return;
  case FMB_SHAPE_CAPSULE:
    v3_set(out, 0, 0, sgn(d[2]) * s->half_length);
    break;
  case FMB_SHAPE_CYLINDER:
    disk_support(d, s->radius, sgn(d[2]) * s->half_length, out);
    return;
  case FMB_SHAPE_CONE: {
    double lo[3], hi[3];
    disk_support(d, s->radius, -s->half_length, lo);
    disk_support(d, s->radius2, s->half_length, hi);
    v3_copy(out, v3_dot(lo, d) >= v3_dot(hi, d) ? lo : hi);
    return;
  }
  case FMB_SHAPE_HULL: {
    int best = 0;
    double bd = -INFINITY;
    for (int i = 0; i < s->n_points; i++) {
      double v = v3_dot(s->points[i], d);
      if (v > bd)
        bd = v, best = i;
    }
    v3_copy(out, s->points[best]);
    return;
  }
  }
  if (!core) {
    double n = sqrt(v3_dot(d, d));
    if (n > 0)
      v3_axpy(out, s->radius / n, d);
    else
      out[0] += s->radius;
  }
}

static void support(const fmb_placed_shape *p, const double dir[3], int core, double out[3]) {
  double dl[3], sl[3] = {0, 0, 0};
  m3_tmulv(dl, p->R, dir);
  local_support(p->shape, dl, core, sl);
  m3_mulv(out, p->R, sl);
  v3_add(out, out, p->pos);
}

void fmb_shape_support(const fmb_placed_shape *p, const double dir[3], double out[3]) {
  support(p, dir, 0, out);
}

/* ---------------------------------------------------------------------------------------
 * GJK distance (Gilbert, Johnson, Keerthi 1988) on the Minkowski difference a - b, with the
 * closest-feature reductions of Ericson, Real-Time Collision Detection §5.1 and §9.5.
 * ------------------------------------------------------------------------------------- */

typedef struct {
  double w[3], a[3], b[3]; /* w = a - b */
} gjk_vertex;

typedef struct {
  gjk_vertex v[4];
  double lam[4];
  int n;
} gjk_simplex;

static void keep(gjk_simplex *s, const int *idx, const double *lam, int n) {
  gjk_vertex t[4];
  for (int i = 0; i < n; i++)
    t[i] = s->v[idx[i]];
  for (int i = 0; i < n; i++) {
    s->v[i] = t[i];
    s->lam[i] = lam[i];
  }
  s->n = n;
}

/* Closest point of triangle (i0, i1, i2) of s to the origin: weights and feature. */
static void closest_triangle(const gjk_simplex *s, int i0, int i1, int i2, int *idx, double *lam,
                             int *n) {
  const double *a = s->v[i0].w, *b = s->v[i1].w, *c = s->v[i2].w;
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  v3_sub(ab, b, a);
  v3_sub(ac, c, a);
  v3_scale(ap, a, -1);
  double d1 = v3_dot(ab, ap), d2 = v3_dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    idx[0] = i0, lam[0] = 1, *n = 1;
    return;
  }
  v3_scale(bp, b, -1);
  double d3 = v3_dot(ab, bp), d4 = v3_dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    idx[0] = i1, lam[0] = 1, *n = 1;
    return;
  }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    idx[0] = i0, idx[1] = i1, lam[0] = 1 - v, lam[1] = v, *n = 2;
    return;
  }
  v3_scale(cp, c, -1);
  double d5 = v3_dot(ab, cp), d6 = v3_dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    idx[0] = i2, lam[0] = 1, *n = 1;
    return;
  }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    idx[0] = i0, idx[1] = i2, lam[0] = 1 - w, lam[1] = w, *n = 2;
    return;
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    idx[0] = i1, idx[1] = i2, lam[0] = 1 - w, lam[1] = w, *n = 2;
    return;
  }
  double den = va + vb + vc;
  if (!(fabs(den) > 0)) { /* degenerate triangle: fall back to a vertex */
    idx[0] = i0, lam[0] = 1, *n = 1;
    return;
  }
  double v = vb / den, w = vc / den;
  idx[0] = i0, idx[1] = i1, idx[2] = i2;
  lam[0] = 1 - v - w, lam[1] = v, lam[2] = w;
  *n = 3;
}

static void combo(const gjk_simplex *s, const int *idx, const double *lam, int n, double out[3]) {
  v3_set(out, 0, 0, 0);
  for (int i = 0; i < n; i++)
    v3_axpy(out, lam[i], s->v[idx[i]].w);
}

/* Reduce s to the feature closest to the origin; returns 1 if the origin is inside. */
static int reduce(gjk_simplex *s, double v[3]) {
  int idx[4] = {0, 1, 2, 3};
  double lam[4] = {1, 0, 0, 0};
  int n = 1;
  if (s->n == 1) {
    v3_copy(v, s->v[0].w);
    s->lam[0] = 1;
    return 0;
  }
  if (s->n == 2) {
    double ab[3];
    v3_sub(ab, s->v[1].w, s->v[0].w);
    double L = v3_dot(ab, ab), t = L > 0 ? -v3_dot(s->v[0].w, ab) / L : 0;
    if (t <= 0)
      idx[0] = 0, lam[0] = 1, n = 1;
    else if (t >= 1)
      idx[0] = 1, lam[0] = 1, n = 1;
    else
      idx[0] = 0, idx[1] = 1, lam[0] = 1 - t, lam[1] = t, n = 2;
  } else if (s->n == 3) {
    closest_triangle(s, 0, 1, 2, idx, lam, &n);
  } else {
    /* tetrahedron: the origin is inside unless it lies beyond some face */
    static const int face[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
    double best = INFINITY;
    int outside_any = 0;
    for (int f = 0; f < 4; f++) {
      const double *a = s->v[face[f][0]].w, *b = s->v[face[f][1]].w, *c = s->v[face[f][2]].w,
                   *d = s->v[face[f][3]].w;
      double ab[3], ac[3], nrm[3], ad[3];
      v3_sub(ab, b, a);
      v3_sub(ac, c, a);
      v3_cross(nrm, ab, ac);
      v3_sub(ad, d, a);
      double so = -v3_dot(a, nrm), sd = v3_dot(ad, nrm);
      if (so * sd >= 0 && sd != 0)
        continue; /* origin on the same side as the opposite vertex */
      outside_any = 1;
      int fi[3];
      double fl[3], p[3];
      int fn;
      closest_triangle(s, face[f][0], face[f][1], face[f][2], fi, fl, &fn);
      combo(s, fi, fl, fn, p);
      double dd = v3_dot(p, p);
      if (dd < best) {
        best = dd;
        n = fn;
        memcpy(idx, fi, sizeof(int) * (size_t)fn);
        memcpy(lam, fl, sizeof(double) * (size_t)fn);
      }
    }
    if (!outside_any) {
      v3_set(v, 0, 0, 0);
      return 1;
    }
  }
  combo(s, idx, lam, n, v);
  keep(s, idx, lam, n);
  return 0;
}

/* Distance between a and b (cores when core = 1). Returns 1 if they intersect, 0 if apart
 * (witness points pa, pb, distance *dist), -1 without convergence. */
static int gjk(const fmb_placed_shape *a, const fmb_placed_shape *b, int core, double tol,
               int max_iter, double pa[3], double pb[3], double *dist) {
  gjk_simplex s;
  double dir[3], nd[3];
  v3_sub(dir, b->pos, a->pos);
  if (v3_dot(dir, dir) == 0)
    v3_set(dir, 1, 0, 0);
  /* first vertex: the support of a - b along dir */
  v3_scale(nd, dir, -1);
  support(a, dir, core, s.v[0].a);
  support(b, nd, core, s.v[0].b);
  v3_sub(s.v[0].w, s.v[0].a, s.v[0].b);
  s.n = 1;
  s.lam[0] = 1;
  double v[3];
  int status = -1;
  for (int it = 0; it < max_iter; it++) {
    if (reduce(&s, v)) {
      status = 1;
      break;
    }
    double vv = v3_dot(v, v);
    double scale = 1.0 + sqrt(fmax(v3_dot(s.v[0].a, s.v[0].a), v3_dot(s.v[0].b, s.v[0].b)));
    if (sqrt(vv) <= 1e-13 * scale) {
      status = 1;
      break;
    }
    gjk_vertex w;
    v3_scale(nd, v, -1);
    support(a, nd, core, w.a);
    support(b, v, core, w.b);
    v3_sub(w.w, w.a, w.b);
    /* convergence: no support point is closer by more than tol along v */
    double gap = (vv - v3_dot(v, w.w)) / sqrt(vv);
    int dup = 0;
    for (int i = 0; i < s.n; i++) {
      double dw[3];
      v3_sub(dw, w.w, s.v[i].w);
      dup |= v3_dot(dw, dw) <= 1e-28 * scale * scale;
    }
    if (gap <= tol || dup) {
      status = 0;
      break;
    }
    s.v[s.n] = w;
    s.lam[s.n] = 0;
    s.n++;
  }
  if (status == 0) {
    v3_set(pa, 0, 0, 0);
    v3_set(pb, 0, 0, 0);
    for (int i = 0; i < s.n; i++) {
      v3_axpy(pa, s.lam[i], s.v[i].a);
      v3_axpy(pb, s.lam[i], s.v[i].b);
    }
    *dist = sqrt(v3_dot(v, v));
  }
  return status;
}

/* ---------------------------------------------------------------------------------------
 * libccd bridge
 * ------------------------------------------------------------------------------------- */

static void ccd_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out) {
  double d[3] = {dir->v[0], dir->v[1], dir->v[2]}, p[3];
  support((const fmb_placed_shape *)obj, d, 0, p);
  for (int k = 0; k < 3; k++)
    out->v[k] = p[k];
}

static void ccd_center(const void *obj, ccd_vec3_t *c) {
  const fmb_placed_shape *p = obj;
  for (int k = 0; k < 3; k++)
    c->v[k] = p->pos[k];
}

static fmb_status numeric(fmb_error *err, const char *msg) {
  return fmb_errorf(err, FMB_ERR_NUMERIC, NULL, 0, "collision", "%s", msg);
}

static fmb_status ccd_penetration(const fmb_placed_shape *a, const fmb_placed_shape *b,
                                  const fmb_ccd_options *o, fmb_proximity *out, fmb_error *err) {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = ccd_support;
  ccd.support2 = ccd_support;
  ccd.center1 = ccd_center;
  ccd.center2 = ccd_center;
  ccd.max_iterations = (unsigned long)o->max_iterations;
  ccd.epa_tolerance = o->tolerance;
  ccd.mpr_tolerance = o->tolerance;
  ccd.dist_tolerance = o->tolerance;
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  int rc = o->method == FMB_CCD_GJK_EPA ? ccdGJKPenetration(a, b, &ccd, &depth, &dir, &pos)
                                        : ccdMPRPenetration(a, b, &ccd, &depth, &dir, &pos);
  if (rc == -2)
    return numeric(err, "libccd EPA ran out of memory");
  if (rc != 0) { /* touching within tolerance: zero depth along the centre line */
    out->intersecting = 1;
    out->distance = 0;
    v3_sub(out->normal, b->pos, a->pos);
    double L = sqrt(v3_dot(out->normal, out->normal));
    if (L > 0)
      v3_scale(out->normal, out->normal, 1.0 / L);
    else
      v3_set(out->normal, 1, 0, 0);
    support(a, out->normal, 0, out->point_a);
    v3_copy(out->point_b, out->point_a);
    v3_copy(out->point, out->point_a);
    return FMB_OK;
  }
  out->intersecting = 1;
  out->distance = -depth;
  for (int k = 0; k < 3; k++) {
    out->normal[k] = dir.v[k];
    out->point[k] = pos.v[k];
  }
  double L = sqrt(v3_dot(out->normal, out->normal));
  if (L > 0)
    v3_scale(out->normal, out->normal, 1.0 / L);
  /* Along the normal the overlap spans [min over b, max over a]; libccd's point (EPA's in
   * particular) can sit off that slab, so it is moved along n to the slab's middle, keeping
   * its tangential position. The deepest points lie half the depth either side. */
  double sa[3], sb[3], mn[3];
  v3_scale(mn, out->normal, -1);
  support(a, out->normal, 0, sa);
  support(b, mn, 0, sb);
  double mid = 0.5 * (v3_dot(sa, out->normal) + v3_dot(sb, out->normal));
  v3_axpy(out->point, mid - v3_dot(out->point, out->normal), out->normal);
  v3_copy(out->point_a, out->point);
  v3_axpy(out->point_a, 0.5 * depth, out->normal);
  v3_copy(out->point_b, out->point);
  v3_axpy(out->point_b, -0.5 * depth, out->normal);
  return FMB_OK;
}

fmb_status fmb_shape_proximity(const fmb_placed_shape *a, const fmb_placed_shape *b,
                               const fmb_ccd_options *opt, fmb_proximity *out, fmb_error *err) {
  fmb_ccd_options dflt;
  if (!opt) {
    fmb_ccd_options_default(&dflt);
    opt = &dflt;
  }
  memset(out, 0, sizeof *out);
  int core = opt->use_margins != 0;
  double ra = core ? margin(a->shape) : 0, rb = core ? margin(b->shape) : 0;
  double pa[3], pb[3], d = 0;
  int rc = gjk(a, b, core, opt->tolerance, opt->max_iterations, pa, pb, &d);
  if (rc < 0)
    return numeric(err, "GJK distance did not converge");
  if (rc == 0 && d > 0) {
    double n[3];
    v3_sub(n, pb, pa);
    v3_scale(n, n, 1.0 / d);
    v3_copy(out->normal, n);
    v3_copy(out->point_a, pa);
    v3_axpy(out->point_a, ra, n);
    v3_copy(out->point_b, pb);
    v3_axpy(out->point_b, -rb, n);
    out->distance = d - ra - rb;
    out->intersecting = out->distance < 0;
    for (int k = 0; k < 3; k++)
      out->point[k] = 0.5 * (out->point_a[k] + out->point_b[k]);
    return FMB_OK;
  }
  return ccd_penetration(a, b, opt, out, err);
}
