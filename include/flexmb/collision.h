/*
 * flexmb collision geometry and contact (the contact/impact phase of capture, §2).
 *
 * Convex shapes fixed to bodies, seen by the narrow phase only through support functions
 * (libccd's model). Distances between separated shapes come from GJK on the shapes' cores
 * (a sphere is a point, a capsule a segment, both with a radius margin); penetration depth,
 * normal and contact point of intersecting shapes come from libccd (MPR by default, or
 * GJK + EPA). A contact force law (Hunt-Crossley or spring-damper, regularized Coulomb
 * friction) turns a proximity into equal and opposite wrenches on the two bodies, in the
 * layout of the input callback (fmb_data_set_input: 6 per body, force at the body origin then
 * torque, inertial frame).
 *
 * Nothing here allocates except the GJK + EPA method, whose polytope lives inside libccd.
 */
#ifndef FLEXMB_COLLISION_H
#define FLEXMB_COLLISION_H

#include "flexmb/flexmb.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------
 * Shapes
 * ---------------------------------------------------------------------------------------- */

typedef enum fmb_shape_kind {
  FMB_SHAPE_SPHERE = 0,   /* radius */
  FMB_SHAPE_BOX = 1,      /* half[3] half extents along the shape axes */
  FMB_SHAPE_CAPSULE = 2,  /* radius, half_length: segment along the shape z axis */
  FMB_SHAPE_CYLINDER = 3, /* radius, half_length: axis z, flat ends at z = +-half_length */
  FMB_SHAPE_CONE = 4,     /* radius at z = -half_length, radius2 at z = +half_length
                             (radius2 = 0: a pointed cone; otherwise a frustum) */
  FMB_SHAPE_HULL = 5      /* convex hull of n_points points (shape frame) */
} fmb_shape_kind;

#define FMB_HULL_MAX_POINTS 64

typedef struct fmb_shape {
  char name[FMB_NAME_MAX];
  fmb_shape_kind kind;
  double radius;
  double radius2;
  double half_length;
  double half[3];
  int n_points;
  double points[FMB_HULL_MAX_POINTS][3];
  double pos[3]; /* shape frame origin in the body frame (m) */
  double R[9];   /* shape frame axes in the body frame (row-major, columns = axes) */
} fmb_shape;

/* A shape placed in the inertial frame: x_world = pos + R x_shape. */
typedef struct fmb_placed_shape {
  const fmb_shape *shape;
  double pos[3];
  double R[9];
} fmb_placed_shape;

/* Check a shape's sizes (all > 0, radius2 >= 0, finite, hull with >= 1 point, R a rotation);
 * FMB_ERR_INPUT with a message in err otherwise. */
FMB_API fmb_status fmb_shape_validate(const fmb_shape *s, fmb_error *err);
/* Place s on a body with origin body_pos and rotation body_A (from fmb_data_body_pose). */
FMB_API void fmb_shape_place(const fmb_shape *s, const double body_pos[3], const double body_A[9],
                             fmb_placed_shape *out);
/* Support point of a placed shape in the inertial direction dir (need not be unit). */
FMB_API void fmb_shape_support(const fmb_placed_shape *p, const double dir[3], double out[3]);
/* Name of a shape kind ("sphere", "box", ...); fmb_shape_kind_parse returns -1 if unknown. */
FMB_API const char *fmb_shape_kind_name(fmb_shape_kind k);
FMB_API int fmb_shape_kind_parse(const char *name);

/* ------------------------------------------------------------------------------------------
 * Narrow phase
 * ---------------------------------------------------------------------------------------- */

typedef enum fmb_ccd_method {
  FMB_CCD_MPR = 0,    /* Minkowski portal refinement (libccd ccdMPRPenetration); no allocation */
  FMB_CCD_GJK_EPA = 1 /* GJK + expanding polytope (libccd ccdGJKPenetration) */
} fmb_ccd_method;

typedef struct fmb_ccd_options {
  fmb_ccd_method method;
  int use_margins;  /* 1 (default): spheres and capsules as cores + radius, so that shallow
                       contacts are exact; libccd only when the cores themselves overlap.
                       0: libccd for every intersecting pair. */
  double tolerance; /* libccd MPR / EPA tolerance and GJK convergence (m), default 1e-9 */
  int max_iterations;
} fmb_ccd_options;

FMB_API void fmb_ccd_options_default(fmb_ccd_options *o);

typedef struct fmb_proximity {
  int intersecting;  /* 1 if the shapes overlap */
  double distance;   /* separation when apart (>= 0); minus the penetration depth otherwise */
  double normal[3];  /* unit, from a towards b (intersecting: translating b by the depth
                        along it separates the shapes) */
  double point[3];   /* contact point (intersecting: libccd's, or midway between the surface
                        points for margin contacts); midpoint of the witness points (apart) */
  double point_a[3]; /* closest point on a (apart; intersecting: deepest point of a in b) */
  double point_b[3]; /* closest point on b (apart; intersecting: deepest point of b in a) */
} fmb_proximity;

/* Distance or penetration of two placed shapes. FMB_ERR_NUMERIC if libccd fails
 * (allocation in EPA) or GJK does not converge within max_iterations. */
FMB_API fmb_status fmb_shape_proximity(const fmb_placed_shape *a, const fmb_placed_shape *b,
                                       const fmb_ccd_options *opt, fmb_proximity *out,
                                       fmb_error *err);

/* ------------------------------------------------------------------------------------------
 * Contact force law
 * ---------------------------------------------------------------------------------------- */

typedef enum fmb_contact_law_kind {
  /* F_n = k d^n (1 + 3/2 alpha dd), clamped at 0 (Hunt & Crossley 1975; for an impact at
   * speed v0 the restitution is about 1 - alpha v0, exactly g(beta v0) = g(-beta v_out)
   * with g(u) = u - ln(1 + u), beta = 3/2 alpha) */
  FMB_CONTACT_HUNT_CROSSLEY = 0,
  /* F_n = k d + c dd, clamped at 0 (Kelvin-Voigt; the clamp keeps it from pulling) */
  FMB_CONTACT_SPRING_DAMPER = 1
} fmb_contact_law_kind;

typedef struct fmb_contact_law {
  fmb_contact_law_kind kind;
  double stiffness;     /* k: N/m^n (Hunt-Crossley), N/m (spring-damper) */
  double exponent;      /* n (Hunt-Crossley; 1.5 = Hertz) */
  double damping;       /* alpha in s/m (Hunt-Crossley), c in N s/m (spring-damper) */
  double friction;      /* Coulomb coefficient mu (0: frictionless) */
  double slip_velocity; /* regularization: |F_t| = mu F_n tanh(|v_t| / slip_velocity) */
} fmb_contact_law;

/* Hertz-like defaults: Hunt-Crossley, k = 1e5 N/m^1.5, n = 1.5, alpha = 0.2 s/m, mu = 0. */
FMB_API void fmb_contact_law_default(fmb_contact_law *law);
FMB_API fmb_status fmb_contact_law_validate(const fmb_contact_law *law, fmb_error *err);
/* Normal force (>= 0) at penetration depth (> 0) and penetration rate (> 0 closing). */
FMB_API double fmb_contact_normal_force(const fmb_contact_law *law, double depth,
                                        double depth_rate);
/* Contact force on b (the force on a is its negative), from the proximity p of a and b and
 * the velocity of b's material point at the contact relative to a's, v_rel (inertial).
 * Zero when the shapes do not overlap. fn_out, ft_out (may be NULL): normal and tangential
 * magnitudes. */
FMB_API void fmb_contact_force(const fmb_contact_law *law, const fmb_proximity *p,
                               const double v_rel[3], double force_b[3], double *fn_out,
                               double *ft_out);

/* A contact pair between a shape on body a and a shape on body b (compiled body indices,
 * -1 = the inertial frame B0). Shapes on flexible bodies sit in the floating frame
 * (their elastic deflection is ignored). */
typedef struct fmb_contact_pair {
  const fmb_shape *shape_a;
  int body_a;
  const fmb_shape *shape_b;
  int body_b;
  fmb_contact_law law;
} fmb_contact_pair;

typedef struct fmb_contact_result {
  fmb_proximity prox;
  double force_b[3]; /* inertial force on b at prox.point */
  double fn, ft;     /* normal and tangential magnitudes */
} fmb_contact_result;

/* Evaluate a pair at the kinematics held in d (valid inside the input callback, which runs
 * after the position and velocity kinematics, or after fmb_outputs_eval) and ADD its wrenches
 * to wrench[6 n] (force at each body origin, then the torque about it). */
FMB_API fmb_status fmb_contact_pair_eval(const fmb_model *m, const fmb_data *d,
                                         const fmb_contact_pair *c, const fmb_ccd_options *opt,
                                         double *wrench, fmb_contact_result *res, fmb_error *err);
/* Velocity of the material point at inertial position x of body b (rigid motion of its frame;
 * zero for b = -1), at the kinematics held in d; NaN if d was created for another model. */
FMB_API void fmb_data_point_velocity(const fmb_model *m, const fmb_data *d, int body,
                                     const double x[3], double v[3]);

#ifdef __cplusplus
}
#endif
#endif /* FLEXMB_COLLISION_H */
