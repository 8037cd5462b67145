/* Monotonic wall-clock time. */
#include <time.h>

#include "util/clock.h"

double fmb_now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
