/* Minimal test harness: CHECK macros count failures; main returns 1 if any check failed.
 *
 * Cases: main() runs each case through RUN_CASE(call), e.g. RUN_CASE(test_energy()) or
 * RUN_CASE(test_lagrange("models/pre_impact_rigid.yaml")). The call's text is the case's name:
 * a failing check says which case it was in,
 *   FAILED in case test_lagrange("models/pre_impact_rigid.yaml"): <file>:<line>: CHECK(<expr>)
 * and TEST_MAIN_END() lists the cases that failed. Checks outside RUN_CASE belong to "main". */
#ifndef FLEXMB_TESTUTIL_H
#define FLEXMB_TESTUTIL_H
#include <math.h>
#include <stdio.h>

static int tu_failures = 0;
static int tu_checks = 0;
static const char *tu_case = "main"; /* the case running (RUN_CASE) */
#define TU_MAX_FAILED_CASES 32
static const char *tu_failed_cases[TU_MAX_FAILED_CASES];
static int tu_n_failed_cases = 0;
static int tu_failures_in_cases = 0; /* failures counted inside RUN_CASE */

/* a case ended with failures: remember its name for TEST_MAIN_END */
static inline void tu_case_failed(const char *name) {
  if (tu_n_failed_cases < TU_MAX_FAILED_CASES)
    tu_failed_cases[tu_n_failed_cases] = name;
  tu_n_failed_cases++;
}

#define RUN_CASE(call)                                                                             \
  do {                                                                                             \
    int tu_before = tu_failures;                                                                   \
    tu_case = #call;                                                                               \
    call;                                                                                          \
    if (tu_failures > tu_before) {                                                                 \
      tu_failures_in_cases += tu_failures - tu_before;                                             \
      tu_case_failed(#call);                                                                       \
    }                                                                                              \
    tu_case = "main";                                                                              \
  } while (0)

#define CHECK(cond)                                                                                \
  do {                                                                                             \
    tu_checks++;                                                                                   \
    if (!(cond)) {                                                                                 \
      tu_failures++;                                                                               \
      fprintf(stderr, "FAILED in case %s: %s:%d: CHECK(%s)\n", tu_case, __FILE__, __LINE__,        \
              #cond);                                                                              \
    }                                                                                              \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                                                      \
  do {                                                                                             \
    double tu_a = (a), tu_b = (b), tu_t = (tol);                                                   \
    tu_checks++;                                                                                   \
    if (!(fabs(tu_a - tu_b) <= tu_t)) {                                                            \
      tu_failures++;                                                                               \
      fprintf(stderr, "FAILED in case %s: %s:%d: CHECK_NEAR: %s = %.17g, %s = %.17g, tol %.3g\n",  \
              tu_case, __FILE__, __LINE__, #a, tu_a, #b, tu_b, tu_t);                              \
    }                                                                                              \
  } while (0)

/* Ends main: the counts, the failed cases by name, exit status 1 if any check failed. A
 * failure outside every case (in main itself) counts as the case "main". */
#define TEST_MAIN_END()                                                                            \
  do {                                                                                             \
    printf("%d checks, %d failed\n", tu_checks, tu_failures);                                      \
    if (tu_failures) {                                                                             \
      int tu_listed =                                                                              \
          tu_n_failed_cases < TU_MAX_FAILED_CASES ? tu_n_failed_cases : TU_MAX_FAILED_CASES;       \
      fprintf(stderr, "failed cases:");                                                            \
      for (int tu_k = 0; tu_k < tu_listed; tu_k++)                                                 \
        fprintf(stderr, " %s;", tu_failed_cases[tu_k]);                                            \
      if (tu_failures > tu_failures_in_cases)                                                      \
        fprintf(stderr, " main;");                                                                 \
      fprintf(stderr, "\n");                                                                       \
    }                                                                                              \
    return tu_failures ? 1 : 0;                                                                    \
  } while (0)
#endif
