/* Monotonic wall-clock time: declared public in flexmb/error.h (fmb_now_s). */
#ifndef FLEXMB_UTIL_CLOCK_H
#define FLEXMB_UTIL_CLOCK_H

#include "flexmb/error.h"

#endif
