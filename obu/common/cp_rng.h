/* Explicit PRNG state (chrony's -s habit): xoshiro256** seeded by splitmix64.
 * No global generator; every user owns a cp_rng_t and logs its seed. */
#ifndef CP_RNG_H
#define CP_RNG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint64_t s[4];
    uint64_t seed;          /* as given, for logs */
    double spare_normal;    /* second Box-Muller value */
    int has_spare;
} cp_rng_t;

void cp_rng_seed(cp_rng_t *r, uint64_t seed);
uint64_t cp_rng_u64(cp_rng_t *r);
/* Uniform in [0, 1). */
double cp_rng_uniform(cp_rng_t *r);
/* Uniform integer in [lo, hi], unbiased; requires lo <= hi. */
int64_t cp_rng_range(cp_rng_t *r, int64_t lo, int64_t hi);
/* Standard normal N(0, 1). */
double cp_rng_normal(cp_rng_t *r);
/* Exponential with the given mean. */
double cp_rng_exponential(cp_rng_t *r, double mean);
/* Gamma(shape k, scale 1), Marsaglia-Tsang; k > 0. */
double cp_rng_gamma(cp_rng_t *r, double k);
/* Beta(a, b) from two gammas. */
double cp_rng_beta(cp_rng_t *r, double a, double b);

#ifdef __cplusplus
}
#endif

#endif /* CP_RNG_H */
