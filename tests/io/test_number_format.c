/* Exact double-to-text (src/io/number_format.c): every formatted value reads back to the same
 * double and is the same text as glibc's %.17g, over random bit patterns, random magnitudes
 * and edge cases. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "io/number_format.h"
#include "testutil.h"

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static uint64_t next(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return rng;
}

int main(void) {
  char buf[64], ref[64];
  long bad = 0, differ = 0, n = 0;
  for (long i = 0; i < 2000000; i++) {
    double x;
    uint64_t b = next();
    if (i % 2) {
      memcpy(&x, &b, sizeof x); /* any bit pattern */
      if (!isfinite(x))
        continue;
    } else {
      x = ((double)(b >> 11) / 9007199254740992.0 - 0.5) * pow(10.0, (double)(i % 41) - 20);
    }
    fmbi_format_double(buf, x);
    double y = strtod(buf, NULL);
    n++;
    if (memcmp(&x, &y, sizeof x) != 0) {
      if (bad < 5)
        fprintf(stderr, "round trip failed: %.17g -> %s\n", x, buf);
      bad++;
    }
    snprintf(ref, sizeof ref, "%.17g", x);
    differ += strcmp(ref, buf) != 0;
  }
  fprintf(stderr, "%ld values: %ld round-trip failures, %ld differ from %%.17g\n", n, bad, differ);
  CHECK(bad == 0);
  CHECK(differ == 0);
  const double edge[] = {0.0,
                         -0.0,
                         1.0,
                         -1.0,
                         0.1,
                         1e-5,
                         1e-4,
                         123456.0,
                         1e16,
                         1e17,
                         9.999999999999999e16,
                         5e-324,
                         1.7976931348623157e308,
                         2.2250738585072014e-308,
                         0.30000000000000004,
                         100.0,
                         1e300,
                         1e-300,
                         1234567890123456.25,
                         1234567890123456.75,
                         1e-16,
                         9.9999999999999998e-17,
                         1e44,
                         9.999999999999999e43,
                         0.5,
                         7450580596923828125.0};
  for (size_t k = 0; k < sizeof edge / sizeof *edge; k++) {
    fmbi_format_double(buf, edge[k]);
    snprintf(ref, sizeof ref, "%.17g", edge[k]);
    CHECK(strcmp(buf, ref) == 0);
    if (strcmp(buf, ref))
      fprintf(stderr, "  %s vs %s\n", buf, ref);
  }
  /* exact ties at the 18th digit: n + 1/4 and n + 3/4 for 16-digit integers n have 18
   * significant digits ending in 5, so %.17g rounds them half to even; and integers beyond
   * 2^53 (19-20 digits) */
  long tie_differ = 0;
  for (long i = 0; i < 200000; i++) {
    double n0 = 1e15 + (double)(next() % 1000000000000000ull), x = n0 + (i % 2 ? 0.25 : 0.75);
    if (i % 3 == 0)
      x = ldexp((double)(next() >> 11), 10 + (int)(i % 20));
    fmbi_format_double(buf, i % 5 ? x : -x);
    snprintf(ref, sizeof ref, "%.17g", i % 5 ? x : -x);
    tie_differ += strcmp(ref, buf) != 0;
    if (strcmp(ref, buf) && tie_differ < 5)
      fprintf(stderr, "  tie: %s vs %s\n", buf, ref);
  }
  fprintf(stderr, "200000 tie and large-integer values: %ld differ from %%.17g\n", tie_differ);
  CHECK(tie_differ == 0);
  fmbi_format_double(buf, NAN);
  CHECK(strcmp(buf, "nan") == 0);
  fmbi_format_double(buf, -INFINITY);
  CHECK(strcmp(buf, "-inf") == 0);
  TEST_MAIN_END();
}
