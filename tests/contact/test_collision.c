/* Collision geometry (src/contact/collision.c) against analytic cases: sphere-box and box-box
 * distances and penetrations (depth, normal, contact point), capsules, cylinders, cones and
 * hulls, for both libccd methods (MPR, GJK + EPA) and with and without core margins. */
#include <math.h>
#include <string.h>

#include "flexmb/collision.h"
#include "testutil.h"

static fmb_shape sphere(double r) {
  fmb_shape s;
  memset(&s, 0, sizeof s);
  s.kind = FMB_SHAPE_SPHERE;
  s.radius = r;
  s.R[0] = s.R[4] = s.R[8] = 1;
  return s;
}

static fmb_shape box(double hx, double hy, double hz) {
  fmb_shape s = sphere(1);
  s.kind = FMB_SHAPE_BOX;
  s.radius = 0;
  s.half[0] = hx, s.half[1] = hy, s.half[2] = hz;
  return s;
}

static void place(const fmb_shape *s, double x, double y, double z, double rz,
                  fmb_placed_shape *p) {
  double pos[3] = {x, y, z}, c = cos(rz), sn = sin(rz);
  double A[9] = {c, -sn, 0, sn, c, 0, 0, 0, 1};
  fmb_shape_place(s, pos, A, p);
}

static fmb_ccd_options opts(fmb_ccd_method m, int margins) {
  fmb_ccd_options o;
  fmb_ccd_options_default(&o);
  o.method = m;
  o.use_margins = margins;
  return o;
}

static fmb_proximity prox(const fmb_placed_shape *a, const fmb_placed_shape *b,
                          const fmb_ccd_options *o) {
  fmb_proximity p;
  fmb_error err;
  fmb_status st = fmb_shape_proximity(a, b, o, &p, &err);
  CHECK(st == FMB_OK);
  return p;
}

/* Sphere of radius 0.5 facing a 2x2x2 box (half 1) along +x: distance |x| - 1.5. */
static void sphere_box_face(void) {
  fmb_shape S = sphere(0.5), B = box(1, 1, 1);
  fmb_placed_shape pb, ps;
  place(&B, 0, 0, 0, 0, &pb);
  for (int margins = 0; margins < 2; margins++)
    for (int m = 0; m < 2; m++) {
      fmb_ccd_options o = opts((fmb_ccd_method)m, margins);
      /* apart */
      place(&S, 2.0, 0.1, -0.2, 0, &ps);
      fmb_proximity p = prox(&pb, &ps, &o);
      CHECK(!p.intersecting);
      CHECK_NEAR(p.distance, 0.5, margins ? 1e-12 : 1e-7);
      CHECK_NEAR(p.normal[0], 1, 1e-6);
      CHECK_NEAR(p.point_a[0], 1.0, 1e-6); /* on the box face */
      CHECK_NEAR(p.point_a[1], 0.1, 1e-6);
      CHECK_NEAR(p.point_b[0], 1.5, 1e-6); /* on the sphere */
      /* shallow penetration 0.1: exact with margins, libccd within its tolerance */
      place(&S, 1.4, 0.1, -0.2, 0, &ps);
      p = prox(&pb, &ps, &o);
      CHECK(p.intersecting);
      CHECK_NEAR(p.distance, -0.1, margins ? 1e-12 : 1e-6);
      CHECK_NEAR(p.normal[0], 1, 1e-6);
      CHECK_NEAR(fabs(p.normal[1]) + fabs(p.normal[2]), 0, 1e-6);
      /* contact point: exactly midway in the overlap (x = 0.95, at the sphere's y, z) for a
       * margin contact; libccd's point lies in the overlap lens */
      if (margins) {
        CHECK_NEAR(p.point[0], 0.95, 1e-12);
        CHECK_NEAR(p.point[1], 0.1, 1e-12);
        CHECK_NEAR(p.point[2], -0.2, 1e-12);
      } else {
        double dx = p.point[0] - 1.4, dy = p.point[1] - 0.1, dz = p.point[2] + 0.2;
        CHECK(p.point[0] <= 1.0 + 1e-6 && dx * dx + dy * dy + dz * dz <= 0.25 + 1e-6);
      }
      /* deep: centre inside the box, 0.3 from the +x face -> depth 0.8 (libccd) */
      place(&S, 0.7, 0.0, 0.0, 0, &ps);
      p = prox(&pb, &ps, &o);
      CHECK(p.intersecting);
      CHECK_NEAR(p.distance, -0.8, 1e-5);
      CHECK_NEAR(p.normal[0], 1, 1e-5);
    }
}

/* Sphere near a box edge and corner: distance to the edge line / corner point. */
static void sphere_box_edge_corner(void) {
  fmb_shape S = sphere(0.25), B = box(1, 2, 3);
  fmb_placed_shape pb, ps;
  place(&B, 0.5, -1, 2, 0, &pb);
  fmb_ccd_options o = opts(FMB_CCD_MPR, 1);
  /* corner (1.5, 1, 5); sphere centre at corner + (0.3, 0.4, 1.2): |.| = 1.3 */
  place(&S, 1.8, 1.4, 6.2, 0, &ps);
  fmb_proximity p = prox(&pb, &ps, &o);
  CHECK_NEAR(p.distance, 1.3 - 0.25, 1e-10);
  CHECK_NEAR(p.normal[2], 1.2 / 1.3, 1e-9);
  CHECK_NEAR(p.point_a[0], 1.5, 1e-9);
  CHECK_NEAR(p.point_a[1], 1.0, 1e-9);
  CHECK_NEAR(p.point_a[2], 5.0, 1e-9);
  /* edge x = 1.5, y = 1, z in [-1, 5]: centre at (1.5 + 0.06, 1 + 0.08, 0.3) -> 0.1 */
  place(&S, 1.56, 1.08, 0.3, 0, &ps);
  p = prox(&pb, &ps, &o);
  CHECK(p.intersecting);
  CHECK_NEAR(p.distance, 0.1 - 0.25, 1e-10);
  CHECK_NEAR(p.normal[0], 0.6, 1e-9);
  CHECK_NEAR(p.normal[1], 0.8, 1e-9);
}

/* Box-box: face-face separation and penetration, with rotation about z of the second. */
static void box_box(void) {
  fmb_shape A = box(1, 1, 1), B = box(0.5, 0.5, 0.5);
  fmb_placed_shape pa, pb;
  place(&A, 0, 0, 0, 0, &pa);
  for (int m = 0; m < 2; m++) {
    fmb_ccd_options o = opts((fmb_ccd_method)m, 1);
    place(&B, 0.1, 0.2, 2.0, 0.3, &pb); /* above the top face: gap 0.5 */
    fmb_proximity p = prox(&pa, &pb, &o);
    CHECK(!p.intersecting);
    CHECK_NEAR(p.distance, 0.5, 1e-9);
    CHECK_NEAR(p.normal[2], 1, 1e-9);
    CHECK_NEAR(p.point_a[2], 1.0, 1e-9);
    CHECK_NEAR(p.point_b[2], 1.5, 1e-9);
    place(&B, 0.1, 0.2, 1.4, 0.3, &pb); /* penetration 0.1 through the top face */
    p = prox(&pa, &pb, &o);
    CHECK(p.intersecting);
    CHECK_NEAR(p.distance, -0.1, 1e-6);
    CHECK_NEAR(p.normal[2], 1, 1e-6);
    /* libccd's point lies in the overlap slab z in [0.9, 1] */
    CHECK(p.point[2] > 0.9 - 1e-6 && p.point[2] < 1.0 + 1e-6);
    if (!(p.point[2] > 0.9 - 1e-6 && p.point[2] < 1.0 + 1e-6))
      fprintf(stderr, "method %d: point %g %g %g\n", m, p.point[0], p.point[1], p.point[2]);
    /* a cube turned 45 deg about z, corner-first into the +x face: its edge reaches
     * x = 1.6 - 0.5 sqrt 2 = 0.89289, depth 0.10711 */
    place(&B, 1.6, 0, 0, M_PI / 4, &pb);
    p = prox(&pa, &pb, &o);
    CHECK(p.intersecting);
    CHECK_NEAR(p.distance, -(1.0 - (1.6 - 0.5 * sqrt(2.0))), 1e-6);
    CHECK_NEAR(p.normal[0], 1, 1e-6);
    /* apart, edge first: gap 1.8 - 0.5 sqrt 2 - 1 */
    place(&B, 1.8, 0, 0, M_PI / 4, &pb);
    p = prox(&pa, &pb, &o);
    CHECK_NEAR(p.distance, 1.8 - 0.5 * sqrt(2.0) - 1.0, 1e-9);
  }
}

/* Capsule, cylinder, cone, hull: distances with known answers. */
static void other_shapes(void) {
  fmb_ccd_options o = opts(FMB_CCD_MPR, 1);
  fmb_shape cap = sphere(0.1), cyl = sphere(0.3), cone = sphere(0.3), hull = sphere(1),
            S = sphere(0.2);
  cap.kind = FMB_SHAPE_CAPSULE, cap.half_length = 1.0;
  cyl.kind = FMB_SHAPE_CYLINDER, cyl.half_length = 0.5;
  cone.kind = FMB_SHAPE_CONE, cone.half_length = 0.5, cone.radius2 = 0.0;
  hull.kind = FMB_SHAPE_HULL, hull.radius = 0;
  hull.n_points = 4;
  double pts[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  memcpy(hull.points, pts, sizeof pts);
  fmb_placed_shape a, b;
  /* two parallel capsules (axis z) 1 m apart: 1 - 0.2 */
  place(&cap, 0, 0, 0, 0, &a);
  place(&cap, 1, 0, 0.5, 0, &b);
  CHECK_NEAR(prox(&a, &b, &o).distance, 0.8, 1e-12);
  /* sphere above a cylinder's flat end, and beside its side */
  place(&cyl, 0, 0, 0, 0, &a);
  place(&S, 0.1, 0.1, 1.0, 0, &b);
  CHECK_NEAR(prox(&a, &b, &o).distance, 0.3, 1e-9);
  place(&S, 0.0, 1.0, 0.2, 0, &b);
  CHECK_NEAR(prox(&a, &b, &o).distance, 0.5, 1e-7);
  /* sphere above the apex of a cone (base radius 0.3 at z = -0.5, apex at z = 0.5) */
  place(&cone, 0, 0, 0, 0, &a);
  place(&S, 0, 0, 1.0, 0, &b);
  CHECK_NEAR(prox(&a, &b, &o).distance, 0.3, 1e-9);
  /* frustum: top radius 0.1 at z = 0.5: sphere just above the top disk's rim */
  cone.radius2 = 0.1;
  place(&cone, 0, 0, 0, 0, &a);
  place(&S, 0.05, 0, 0.9, 0, &b);
  CHECK_NEAR(prox(&a, &b, &o).distance, 0.2, 1e-9);
  /* tetrahedron hull and a sphere on the far side of its slanted face x+y+z = 1 */
  place(&hull, 0, 0, 0, 0, &a);
  double t = 1.0 / 3.0 + 0.5 / sqrt(3.0);
  place(&S, t, t, t, 0, &b);
  fmb_proximity p = prox(&a, &b, &o);
  CHECK_NEAR(p.distance, 0.3, 1e-9);
  CHECK_NEAR(p.normal[0], 1 / sqrt(3.0), 1e-9);
  /* penetration of a sphere into the cylinder's side (libccd with margins off) */
  fmb_ccd_options o2 = opts(FMB_CCD_GJK_EPA, 0);
  place(&cyl, 0, 0, 0, 0, &a);
  place(&S, 0.45, 0, 0, 0, &b);
  p = prox(&a, &b, &o2);
  CHECK(p.intersecting);
  CHECK_NEAR(p.distance, -0.05, 1e-4);
}

static void validation(void) {
  fmb_error err;
  fmb_shape s = box(1, 1, 1);
  CHECK(fmb_shape_validate(&s, &err) == FMB_OK);
  s.half[1] = -1;
  CHECK(fmb_shape_validate(&s, &err) == FMB_ERR_INPUT);
  s = sphere(1);
  s.R[0] = -1; /* reflection */
  CHECK(fmb_shape_validate(&s, &err) == FMB_ERR_INPUT);
  CHECK(fmb_shape_kind_parse("cone") == FMB_SHAPE_CONE);
  CHECK(fmb_shape_kind_parse("torus") == -1);
}

int main(void) {
  RUN_CASE(sphere_box_face());
  RUN_CASE(sphere_box_edge_corner());
  RUN_CASE(box_box());
  RUN_CASE(other_shapes());
  RUN_CASE(validation());
  TEST_MAIN_END();
}
