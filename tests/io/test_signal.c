/* Tests of src/io/signal.c: constants, sinusoids, sums, tables. */
#include <math.h>
#include <string.h>
#include <stdlib.h>

#include "flexmb/files.h"
#include "testutil.h"

static void test_const_and_sine(void) {
  fmb_signal *c = fmb_signal_const(-3.5);
  CHECK(c != NULL);
  CHECK(fmb_signal_eval(c, 0.0) == -3.5);
  CHECK(fmb_signal_eval(c, 1e6) == -3.5);
  fmb_signal_free(c);

  const double pi = 3.14159265358979323846;
  fmb_signal *s = fmb_signal_sine(10.0, pi / 2.0, pi / 4.0, 0.5);
  CHECK(s != NULL);
  for (double t = 0.0; t <= 20.0; t += 0.37)
    CHECK_NEAR(fmb_signal_eval(s, t), 0.5 + 10.0 * sin(pi * t / 2.0 + pi / 4.0), 1e-13);
  fmb_signal_free(s);
}

static void test_sum(void) {
  const double pi = 3.14159265358979323846;
  fmb_signal *inner[2] = {fmb_signal_const(1.0), fmb_signal_sine(2.0, pi, 0.0, 0.0)};
  fmb_signal *terms[3] = {fmb_signal_const(-3.0), fmb_signal_sum(inner, 2),
                          fmb_signal_sine(1.0, 1.0, 0.0, 0.0)};
  fmb_signal *s = fmb_signal_sum(terms, 3); /* owns everything now */
  CHECK(s != NULL);
  for (double t = -1.0; t <= 3.0; t += 0.25)
    CHECK_NEAR(fmb_signal_eval(s, t), -3.0 + 1.0 + 2.0 * sin(pi * t) + sin(t), 1e-14);
  fmb_signal_free(s);
  fmb_signal *empty = fmb_signal_sum(NULL, 0);
  CHECK(empty != NULL && fmb_signal_eval(empty, 1.0) == 0.0);
  fmb_signal_free(empty);
  CHECK(fmb_signal_eval(NULL, 1.0) == 0.0); /* no signal = 0 */
  fmb_signal_free(NULL);
}

static void test_table(void) {
  double t[4] = {0.0, 1.0, 3.0, 3.5};
  double v[4] = {0.0, 10.0, 30.0, -5.0};
  fmb_signal *s = fmb_signal_table(t, v, 4);
  CHECK(s != NULL);
  t[1] = 99.0;                            /* the table copied its arrays */
  CHECK(fmb_signal_eval(s, -5.0) == 0.0); /* held before the first sample */
  CHECK(fmb_signal_eval(s, 0.0) == 0.0);
  CHECK_NEAR(fmb_signal_eval(s, 0.25), 2.5, 1e-15);
  CHECK(fmb_signal_eval(s, 1.0) == 10.0);
  CHECK_NEAR(fmb_signal_eval(s, 2.0), 20.0, 1e-14);
  CHECK_NEAR(fmb_signal_eval(s, 3.25), 12.5, 1e-13);
  CHECK(fmb_signal_eval(s, 3.5) == -5.0);
  CHECK(fmb_signal_eval(s, 100.0) == -5.0); /* held after the last sample */
  fmb_signal_free(s);

  double t1[1] = {2.0}, v1[1] = {7.0};
  fmb_signal *one = fmb_signal_table(t1, v1, 1);
  CHECK(one != NULL && fmb_signal_eval(one, -1.0) == 7.0 && fmb_signal_eval(one, 5.0) == 7.0);
  fmb_signal_free(one);

  double tbad[3] = {0.0, 1.0, 1.0}, vbad[3] = {0, 1, 2};
  CHECK(fmb_signal_table(tbad, vbad, 3) == NULL); /* not strictly increasing */
  double tnan[2] = {0.0, NAN};
  CHECK(fmb_signal_table(tnan, vbad, 2) == NULL);
  CHECK(fmb_signal_table(t, v, 0) == NULL);
  /* the same refusals, saying why */
  fmb_error err;
  CHECK(fmb_signal_table_err(tbad, vbad, 3, &err) == NULL && err.status == FMB_ERR_INPUT);
  CHECK(strstr(err.msg, "row 2: t = 1 is not after") != NULL);
  CHECK(fmb_signal_table_err(tnan, vbad, 2, &err) == NULL &&
        strstr(err.msg, "row 1: a non-finite"));
  CHECK(fmb_signal_table_err(t, v, 0, &err) == NULL && strstr(err.msg, "n = 0") != NULL);
  double tok[2] = {0.0, 2.0};
  fmb_signal *ok = fmb_signal_table_err(tok, vbad, 2, &err);
  CHECK(ok != NULL && fmb_signal_eval(ok, 1.0) == 0.5);
  fmb_signal_free(ok);
}

/* The spin-up profile: rate, angle and acceleration at known points, each the derivative of
 * the one before (central differences), continuous at T; refused arguments. */
static void test_spinup(void) {
  double W = 4, T = 15;
  fmb_signal *q = fmb_signal_spinup(W, T, 0), *r = fmb_signal_spinup(W, T, 1),
             *a = fmb_signal_spinup(W, T, 2);
  CHECK(q && r && a);
  CHECK(fmb_signal_eval(r, 0) == 0 && fmb_signal_eval(q, 0) == 0);
  CHECK_NEAR(fmb_signal_eval(r, 7.5), W / T * 7.5, 1e-14); /* sin(pi) = 0 */
  CHECK_NEAR(fmb_signal_eval(a, 7.5), 2 * W / T, 1e-14);
  CHECK_NEAR(fmb_signal_eval(r, 20), W, 0);
  CHECK_NEAR(fmb_signal_eval(q, T), 0.5 * W * T, 1e-12);
  CHECK_NEAR(fmb_signal_eval(q, 20), 0.5 * W * T + W * 5, 1e-12);
  const double ts[5] = {1.0, 6.3, 14.99, 15.01, 25};
  for (int k = 0; k < 5; k++) {
    double t = ts[k], h = 1e-5;
    CHECK_NEAR((fmb_signal_eval(q, t + h) - fmb_signal_eval(q, t - h)) / (2 * h),
               fmb_signal_eval(r, t), 1e-8);
    CHECK_NEAR((fmb_signal_eval(r, t + h) - fmb_signal_eval(r, t - h)) / (2 * h),
               fmb_signal_eval(a, t), 1e-8);
  }
  CHECK(!fmb_signal_spinup(W, 0, 1) && !fmb_signal_spinup(W, T, 3) &&
        !fmb_signal_spinup(NAN, T, 0));
  fmb_signal_free(q), fmb_signal_free(r), fmb_signal_free(a);
}

int main(void) {
  RUN_CASE(test_spinup());
  RUN_CASE(test_const_and_sine());
  RUN_CASE(test_sum());
  RUN_CASE(test_table());
  TEST_MAIN_END();
}
