/* Fast, exact text for doubles in CSV output.
 *
 * printf("%.17g") is exact but slow (glibc's multiprecision path), and a 20-s run writes
 * about 160,000 numbers. Seventeen significant digits always identify a double: the half
 * spacing of 17-digit decimals is at most 5e-17 relative, below half an ulp (>= 5.55e-17
 * relative). Here the 17 digits are computed in long double (64-bit mantissa): the scaled
 * value x 10^(16-e) carries a relative error below 3e-19, i.e. under 0.01 units of the last
 * digit, so rounding it gives the correctly rounded digits unless it lies within 0.02 units of
 * a tie; those rare values (about 4 %) go to printf, which rounds the exact value (ties to
 * even). The text is therefore the same as %.17g's, and reads back to exactly x. The layout
 * follows %.17g: trailing zeros dropped, exponent form below 1e-4 and from 1e17. Tested in
 * tests/test_number_format.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "number_format.h"

/* 10^k for k in [-350, 350], built once from exact powers (10^0..10^27 are exact in long
 * double) */
static long double pow10_table[701];
static int pow10_ready = 0;

static void pow10_init(void) {
  long double exact[28];
  exact[0] = 1.0L;
  for (int i = 1; i < 28; i++)
    exact[i] = exact[i - 1] * 10.0L;
  for (int k = 0; k <= 350; k++) {
    /* 10^k = (10^27)^q 10^r with few roundings; powl for the large part */
    int q = k / 27, r = k % 27;
    long double v = exact[r];
    if (q)
      v *= powl(exact[27], (long double)q);
    pow10_table[350 + k] = v;
    pow10_table[350 - k] = 1.0L / v;
  }
  pow10_ready = 1;
}

int fmb_format_double(char *buf, double x) {
  char *p = buf;
  if (isnan(x)) {
    strcpy(buf, "nan");
    return 3;
  }
  if (signbit(x))
    *p++ = '-';
  if (isinf(x)) {
    strcpy(p, "inf");
    return (int)(p - buf) + 3;
  }
  if (x == 0.0) {
    *p++ = '0';
    *p = '\0';
    return (int)(p - buf);
  }
  if (!pow10_ready)
    pow10_init();
  long double ax = fabsl((long double)x);
  int bexp;
  frexp(x, &bexp);
  int e = (int)floor((bexp - 1) * 0.30102999566398120); /* estimate of floor(log10 |x|) */
  unsigned long long mant = 0;
  for (int tries = 0; tries < 3; tries++) {
    int k = 16 - e;
    long double scaled = ax * pow10_table[350 + k];
    long double fl = floorl(scaled), frac = scaled - fl;
    if (fabsl(frac - 0.5L) < 0.02L) /* near a tie: let printf round the exact value */
      return snprintf(buf, 32, "%.17g", x);
    long double r = frac > 0.5L ? fl + 1.0L : fl;
    if (r >= 1e17L) {
      e++;
      continue;
    }
    if (r < 1e16L) {
      e--;
      continue;
    }
    mant = (unsigned long long)r;
    break;
  }
  char dg[18];
  for (int i = 16; i >= 0; i--) {
    dg[i] = (char)('0' + mant % 10);
    mant /= 10;
  }
  int nd = 17;
  while (nd > 1 && dg[nd - 1] == '0')
    nd--;
  if (e < -4 || e >= 17) {
    *p++ = dg[0];
    if (nd > 1) {
      *p++ = '.';
      memcpy(p, dg + 1, (size_t)nd - 1);
      p += nd - 1;
    }
    *p++ = 'e';
    int ee = e;
    *p++ = ee < 0 ? '-' : '+';
    if (ee < 0)
      ee = -ee;
    if (ee >= 100)
      *p++ = (char)('0' + ee / 100);
    *p++ = (char)('0' + (ee / 10) % 10);
    *p++ = (char)('0' + ee % 10);
  } else if (e >= 0) {
    int ip = e + 1; /* digits before the point */
    for (int i = 0; i < ip; i++)
      *p++ = i < nd ? dg[i] : '0';
    if (nd > ip) {
      *p++ = '.';
      memcpy(p, dg + ip, (size_t)(nd - ip));
      p += nd - ip;
    }
  } else {
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -e - 1; i++)
      *p++ = '0';
    memcpy(p, dg, (size_t)nd);
    p += nd;
  }
  *p = '\0';
  return (int)(p - buf);
}

void fmb_csv_put(FILE *fp, int first, double v) {
  char buf[40];
  int n = 0;
  if (!first)
    buf[n++] = ',';
  n += fmb_format_double(buf + n, v);
  fwrite(buf, 1, (size_t)n, fp);
}
