/* Pseudo-random numbers (internal): splitmix64 (Steele, Lea and Flood 2014), a generator and
 * the seeder of others, and xoshiro256** (Blackman and Vigna 2018) for long streams. Both are
 * pure functions of their state, so a seeded run repeats bit for bit on every machine. */
#ifndef FLEXMB_UTIL_RANDOM_H
#define FLEXMB_UTIL_RANDOM_H

#include <stdint.h>

/* One splitmix64 step: advance *x and return its next output. */
uint64_t fmbi_splitmix64(uint64_t *x);

/* xoshiro256** */
typedef struct fmbi_rng {
  uint64_t s[4];
} fmbi_rng;
/* The state from splitmix64 started at seed ^ (0x9E3779B97F4A7C15 (stream + 1)). */
void fmbi_rng_seed(fmbi_rng *r, uint64_t seed, uint64_t stream);
uint64_t fmbi_rng_next(fmbi_rng *r);
double fmbi_rng_uniform(fmbi_rng *r); /* in (0, 1): ((x >> 11) + 0.5) 2^-53 */
double fmbi_rng_gauss(fmbi_rng *r);   /* N(0, 1): sqrt(-2 ln u1) cos(2 pi u2) */

#endif
