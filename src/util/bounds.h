/* The bounds of accepted input values (internal; docs/file_formats.md, "Bounds of values").
 * A finite value can still overflow in the products it enters later (an angle in degrees
 * times pi/180, a frequency times 2 pi and squared, 2 pi over a period, a position squared in
 * a distance, a mass times a rate squared): the readers refuse values beyond these bounds at
 * their line, with the bound. Each is far beyond any real space robot and far enough from
 * the overflow of a double (1.8e308) that the products of bounded values stay finite. */
#ifndef FLEXMB_UTIL_BOUNDS_H
#define FLEXMB_UTIL_BOUNDS_H

#define FMB_BOUND_LENGTH 1e9      /* m: positions, offsets, points, extents, radii */
#define FMB_BOUND_ANGLE 1e6       /* rad: angles, phases (about 5.7e7 deg) */
#define FMB_BOUND_RATE 1e6        /* m/s, rad/s, and modal coordinates and their rates */
#define FMB_BOUND_LOAD 1e12       /* N, N m: forces, torques, their limits */
#define FMB_BOUND_OMEGA 1e9       /* rad/s: the angular frequency of a sine (2 pi f, 2 pi / T) */
#define FMB_BOUND_GAIN 1e12       /* control gains (N m/rad, N m s/rad), contact stiffness */
#define FMB_BOUND_TIME 1e12       /* s: times of tables, durations, periods */
#define FMB_BOUND_MASS 1e12       /* kg: body and node masses */
#define FMB_BOUND_INERTIA 1e24    /* kg m^2: inertia tensor elements */
#define FMB_BOUND_FREQ_HZ 1e9     /* Hz: modal frequencies (K = (2 pi f)^2) */
#define FMB_BOUND_ZETA 1e3        /* modal damping ratios (C = 2 zeta omega) */
#define FMB_BOUND_ITERATIONS 1000 /* iterations of the Gauss solve's refinement */
/* bodies of a model, refused by the compiler at the first body beyond: its tables and the
 * data's grow as the square of the count (a chain's G layout n (n + 1) / 2 blocks of 6 rows,
 * Z ny x ny); the URDF reader refuses a file that would pass it before the file's document
 * is built */
#define FMB_BOUND_BODIES 5000
/* shapes (geometry) of a model, a few per body */
#define FMB_BOUND_SHAPES 50000

#endif
