/* Fast, exact text for doubles in CSV output.
 *
 * printf("%.17g") is exact but slow (glibc's multiprecision path), and a 20-s run writes
 * about 180,000 numbers. Seventeen significant digits always identify a double: the half
 * spacing of 17-digit decimals is at most 5e-17 relative, below half an ulp (>= 5.55e-17
 * relative). The text is the same as %.17g's (trailing zeros dropped, exponent form below
 * 1e-4 and from 1e17), and reads back to exactly x.
 *
 * The digits: with x = M 2^E (M the 53-bit significand) and e = floor(log10 |x|), the 17
 * digits are R = round(x 10^k), k = 16 - e, rounded to nearest with ties to even as printf
 * does. x 10^k = (M 5^k) 2^(k+E) for k >= 0, and = M 2^(E+k) / 5^-k for k < 0; with 128-bit
 * integers both are exact for 1e-16 <= |x| < 1e44 (5^32 M < 2^128; 5^27 < 2^64), so R, the
 * remainder and the tie are exact. Outside that range (and without __int128) the 17 digits
 * come from long double (64-bit mantissa): the scaled value carries a relative error below
 * 3e-19, under 0.01 units of the last digit, so its rounding is right unless it lies within
 * 0.02 units of a tie, and those values go to printf. Tested against printf in
 * tests/io/test_number_format.c (random bit patterns and magnitudes, exact ties). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "io/number_format.h"

/* 10^k and 10^-k for k in [0, 350] as long double constants: the compiler rounds each
 * literal once (relative error <= 2^-64 with the x87 format), nothing is computed or written
 * at run time, so any number of threads may format at once. */
#define P10_(s, d)                                                                                 \
  1e##s##d##0L, 1e##s##d##1L, 1e##s##d##2L, 1e##s##d##3L, 1e##s##d##4L, 1e##s##d##5L,              \
      1e##s##d##6L, 1e##s##d##7L, 1e##s##d##8L, 1e##s##d##9L
#define P10_TABLE(s)                                                                               \
  {                                                                                                \
    P10_(s, ), P10_(s, 1), P10_(s, 2), P10_(s, 3), P10_(s, 4), P10_(s, 5), P10_(s, 6), P10_(s, 7), \
        P10_(s, 8), P10_(s, 9), P10_(s, 10), P10_(s, 11), P10_(s, 12), P10_(s, 13), P10_(s, 14),   \
        P10_(s, 15), P10_(s, 16), P10_(s, 17), P10_(s, 18), P10_(s, 19), P10_(s, 20), P10_(s, 21), \
        P10_(s, 22), P10_(s, 23), P10_(s, 24), P10_(s, 25), P10_(s, 26), P10_(s, 27), P10_(s, 28), \
        P10_(s, 29), P10_(s, 30), P10_(s, 31), P10_(s, 32), P10_(s, 33), P10_(s, 34), 1e##s##350L  \
  }
static const long double pow10_pos[351] = P10_TABLE();  /* pow10_pos[k] = 10^k */
static const long double pow10_neg[351] = P10_TABLE(-); /* pow10_neg[k] = 10^-k */
#undef P10_TABLE
#undef P10_

/* 10^k for |k| <= 350 */
static long double pow10_ld(int k) {
  return k >= 0 ? pow10_pos[k] : pow10_neg[-k];
}

#if defined(__SIZEOF_INT128__)
typedef unsigned __int128 u128;

/* R = round(|x| 10^(16-e)) exactly (ties to even) into *mant for the decimal exponent e
 * (adjusted so that 1e16 <= R < 1e17); 0 if |x| is outside the exact range. */
static int digits17_exact(double x, int e, unsigned long long *mant, int *e_out) {
  /* 5^0 .. 5^27 (5^27 < 2^64 < 5^28) */
  // clang-format off
  static const unsigned long long pow5[28] = {
      1ull, 5ull, 25ull, 125ull, 625ull, 3125ull, 15625ull, 78125ull, 390625ull, 1953125ull,
      9765625ull, 48828125ull, 244140625ull, 1220703125ull, 6103515625ull, 30517578125ull,
      152587890625ull, 762939453125ull, 3814697265625ull, 19073486328125ull,
      95367431640625ull, 476837158203125ull, 2384185791015625ull, 11920928955078125ull,
      59604644775390625ull, 298023223876953125ull, 1490116119384765625ull,
      7450580596923828125ull};
  // clang-format on
  uint64_t bits;
  memcpy(&bits, &x, sizeof bits);
  int bexp = (int)((bits >> 52) & 0x7ff);
  if (bexp == 0) /* subnormal */
    return 0;
  uint64_t M = (bits & ((1ull << 52) - 1)) | (1ull << 52);
  int E = bexp - 1075;
  for (int tries = 0; tries < 3; tries++) {
    int k = 16 - e;
    u128 R;
    if (k >= 0) {
      if (k > 32)
        return 0;
      u128 p5 = k <= 27 ? (u128)pow5[k] : (u128)pow5[27] * pow5[k - 27];
      u128 P = p5 * M; /* < 2^128 for k <= 32 */
      int t = k + E;
      if (t >= 0) {
        if (t > 10)
          return 0;
        R = P << t;
      } else {
        int sh = -t;
        if (sh >= 127)
          return 0;
        R = P >> sh;
        u128 rem = P - (R << sh), half = (u128)1 << (sh - 1);
        if (rem > half || (rem == half && (R & 1)))
          R++;
      }
    } else {
      int kk = -k, t = E - kk;
      if (kk > 27 || t < 0 || t > 74)
        return 0;
      u128 N = (u128)M << t, d = pow5[kk];
      R = N / d;
      u128 rem = N - R * d; /* d is odd: 2 rem == d never happens, so no tie */
      if (2 * rem > d)
        R++;
    }
    if (R >= (u128)100000000000000000ull) {
      e++;
      continue;
    }
    if (R < (u128)10000000000000000ull) {
      e--;
      continue;
    }
    *mant = (unsigned long long)R;
    *e_out = e;
    return 1;
  }
  return 0;
}
#endif

/* The same digits from long double, or -1 near a tie (the caller then uses printf). */
static int digits17_long_double(double x, int e, unsigned long long *mant, int *e_out) {
  long double ax = fabsl((long double)x);
  for (int tries = 0; tries < 3; tries++) {
    int k = 16 - e;
    long double scaled = ax * pow10_ld(k);
    long double fl = floorl(scaled), frac = scaled - fl;
    if (fabsl(frac - 0.5L) < 0.02L) /* near a tie: let printf round the exact value */
      return -1;
    long double r = frac > 0.5L ? fl + 1.0L : fl;
    if (r >= 1e17L) {
      e++;
      continue;
    }
    if (r < 1e16L) {
      e--;
      continue;
    }
    *mant = (unsigned long long)r;
    *e_out = e;
    return 1;
  }
  return -1;
}

int fmbi_format_double(char *buf, double x) {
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
  /* estimate of floor(log10 |x|) from the binary exponent: log10(2) ~ 78913 / 2^18 (the
   * digit routines correct it by one either way) */
  uint64_t bits;
  memcpy(&bits, &x, sizeof bits);
  int bexp = (int)((bits >> 52) & 0x7ff) - 1023;
  int e = bexp >= 0 ? (bexp * 78913) >> 18 : -((-bexp * 78913 + (1 << 18) - 1) >> 18);
  unsigned long long mant = 0;
  int ok = 0;
#if defined(__SIZEOF_INT128__)
  ok = digits17_exact(x, e, &mant, &e);
#endif
  if (!ok && digits17_long_double(x, e, &mant, &e) != 1)
    return snprintf(buf, 32, "%.17g", x);
  /* 17 digits: the leading one, then eight pairs from two 8-digit halves */
  static const char pairs[] = "00010203040506070809101112131415161718192021222324252627282930"
                              "31323334353637383940414243444546474849505152535455565758596061"
                              "6263646566676869707172737475767778798081828384858687888990919293"
                              "949596979899";
  char dg[18];
  unsigned long long top = mant / 100000000ull;
  unsigned lo = (unsigned)(mant - top * 100000000ull), hi = (unsigned)(top % 100000000ull);
  dg[0] = (char)('0' + top / 100000000ull);
  for (int i = 3; i >= 0; i--) {
    memcpy(dg + 1 + 2 * i, pairs + 2 * (hi % 100), 2);
    memcpy(dg + 9 + 2 * i, pairs + 2 * (lo % 100), 2);
    hi /= 100, lo /= 100;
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

void fmbi_csv_row_begin(fmbi_csv_row *r, FILE *fp) {
  r->fp = fp;
  r->n = 0;
  r->fields = 0;
}

void fmbi_csv_row_put(fmbi_csv_row *r, double v) {
  if (r->n > sizeof r->buf - 40) { /* room for a separator and 25 characters */
    fwrite(r->buf, 1, r->n, r->fp);
    r->n = 0;
  }
  if (r->fields++)
    r->buf[r->n++] = ',';
  r->n += (size_t)fmbi_format_double(r->buf + r->n, v);
}

void fmbi_csv_row_end(fmbi_csv_row *r) {
  r->buf[r->n++] = '\n';
  fwrite(r->buf, 1, r->n, r->fp);
  r->n = 0;
  r->fields = 0;
}
