/* aq_test_rng.h -- the tests' random numbers: splitmix64, seeded per
 * generated model so that every model can be made again from its seed. */
#ifndef AQ_TEST_RNG_H
#define AQ_TEST_RNG_H

#include <stdint.h>

typedef struct rng { uint64_t s; } rng;

static inline uint64_t rnext(rng *r) {
  uint64_t z = (r->s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/* Uniform in [a, b). */
static inline double runi(rng *r, double a, double b) {
  return a + (b - a) * ((double)(rnext(r) >> 11) * (1.0 / 9007199254740992.0));
}

/* Uniform integer in a..b inclusive. */
static inline int rint_(rng *r, int a, int b) { return a + (int)(rnext(r) % (uint64_t)(b - a + 1)); }

#endif /* AQ_TEST_RNG_H */
