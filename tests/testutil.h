/* Minimal test harness: CHECK macros count failures; main returns the failure count. */
#ifndef FLEXMB_TESTUTIL_H
#define FLEXMB_TESTUTIL_H
#include <math.h>
#include <stdio.h>

static int tu_failures = 0;
static int tu_checks = 0;

#define CHECK(cond)                                                                                \
  do {                                                                                             \
    tu_checks++;                                                                                   \
    if (!(cond)) {                                                                                 \
      tu_failures++;                                                                               \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);                     \
    }                                                                                              \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                                                      \
  do {                                                                                             \
    double tu_a = (a), tu_b = (b), tu_t = (tol);                                                   \
    tu_checks++;                                                                                   \
    if (!(fabs(tu_a - tu_b) <= tu_t)) {                                                            \
      tu_failures++;                                                                               \
      fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.17g, %s = %.17g, tol %.3g\n", __FILE__,    \
              __LINE__, #a, tu_a, #b, tu_b, tu_t);                                                 \
    }                                                                                              \
  } while (0)

#define TEST_MAIN_END()                                                                            \
  do {                                                                                             \
    printf("%d checks, %d failed\n", tu_checks, tu_failures);                                      \
    return tu_failures ? 1 : 0;                                                                    \
  } while (0)
#endif
