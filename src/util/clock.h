/* Monotonic wall-clock time (internal). */
#ifndef FLEXMB_UTIL_CLOCK_H
#define FLEXMB_UTIL_CLOCK_H

/* Seconds since an arbitrary origin, monotonic (for the reports' wall_s). */
double fmb_now_s(void);

#endif
