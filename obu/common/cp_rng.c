#include "cp_rng.h"

#include <math.h>

#define CP_RNG_PI 3.14159265358979323846

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void cp_rng_seed(cp_rng_t *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
    r->seed = seed;
    r->has_spare = 0;
    r->spare_normal = 0.0;
}

uint64_t cp_rng_u64(cp_rng_t *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double cp_rng_uniform(cp_rng_t *r)
{
    return (double)(cp_rng_u64(r) >> 11) * 0x1.0p-53;
}

int64_t cp_rng_range(cp_rng_t *r, int64_t lo, int64_t hi)
{
    uint64_t span = (uint64_t)(hi - lo) + 1u;
    if (span == 0)                       /* full 64-bit range */
        return (int64_t)cp_rng_u64(r);
    uint64_t limit = UINT64_MAX - UINT64_MAX % span;
    uint64_t v;
    do {
        v = cp_rng_u64(r);
    } while (v >= limit);
    return lo + (int64_t)(v % span);
}

double cp_rng_normal(cp_rng_t *r)
{
    if (r->has_spare) {
        r->has_spare = 0;
        return r->spare_normal;
    }
    double u1, u2;
    do {
        u1 = cp_rng_uniform(r);
    } while (u1 <= 0.0);
    u2 = cp_rng_uniform(r);
    double m = sqrt(-2.0 * log(u1));
    r->spare_normal = m * sin(2.0 * CP_RNG_PI * u2);
    r->has_spare = 1;
    return m * cos(2.0 * CP_RNG_PI * u2);
}

double cp_rng_exponential(cp_rng_t *r, double mean)
{
    double u;
    do {
        u = cp_rng_uniform(r);
    } while (u <= 0.0);
    return -mean * log(u);
}

double cp_rng_gamma(cp_rng_t *r, double k)
{
    if (k < 1.0) {
        double u;
        do {
            u = cp_rng_uniform(r);
        } while (u <= 0.0);
        return cp_rng_gamma(r, k + 1.0) * pow(u, 1.0 / k);
    }
    double d = k - 1.0 / 3.0, c = 1.0 / sqrt(9.0 * d);
    for (;;) {
        double x = cp_rng_normal(r), v = 1.0 + c * x;
        if (v <= 0.0)
            continue;
        v = v * v * v;
        double u = cp_rng_uniform(r);
        if (u < 1.0 - 0.0331 * x * x * x * x)
            return d * v;
        if (u > 0.0 && log(u) < 0.5 * x * x + d * (1.0 - v + log(v)))
            return d * v;
    }
}

double cp_rng_beta(cp_rng_t *r, double a, double b)
{
    double x = cp_rng_gamma(r, a), y = cp_rng_gamma(r, b);
    return x / (x + y);
}
