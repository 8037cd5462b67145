/* Pseudo-random numbers (see random.h). */
#include "util/random.h"

#include <math.h>

uint64_t fmbi_splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void fmbi_rng_seed(fmbi_rng *r, uint64_t seed, uint64_t stream) {
  uint64_t x = seed ^ (0x9E3779B97F4A7C15ull * (stream + 1));
  for (int i = 0; i < 4; i++)
    r->s[i] = fmbi_splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

uint64_t fmbi_rng_next(fmbi_rng *r) {
  uint64_t *s = r->s, out = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return out;
}

double fmbi_rng_uniform(fmbi_rng *r) {
  return ((double)(fmbi_rng_next(r) >> 11) + 0.5) * 0x1.0p-53;
}

double fmbi_rng_gauss(fmbi_rng *r) {
  double u1 = fmbi_rng_uniform(r), u2 = fmbi_rng_uniform(r);
  return sqrt(-2.0 * log(u1)) * cos(2.0 * 3.14159265358979323846 * u2);
}
