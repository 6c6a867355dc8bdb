/* Statistics of the experiment: percentile bootstrap over episodes (seeded
 * cp_rng_t, B resamples of n episodes with replacement; the interval is
 * the (B * 0.025)-th and (B * 0.975)-th smallest resampled statistic by
 * nearest rank) and paired comparisons. */
#ifndef T2_STATS_H
#define T2_STATS_H

#include <cstdint>
#include <vector>

namespace t2 {

struct Interval {
    double lo = 0, hi = 0;
};

/* Nearest-rank quantile of sorted values: the ceil(q n)-th smallest (q in
 * (0, 1]; q = 0 gives the smallest). */
double quantile_sorted(const std::vector<double> &sorted, double q);

/* 95 % bootstrap interval of the mean of x. */
Interval bootstrap_mean(const std::vector<double> &x, int resamples, uint64_t seed);

/* 95 % bootstrap interval of the pooled ratio sum(num) / sum(den) over
 * episodes (resampling episodes); resamples with sum(den) = 0 count as 0. */
Interval bootstrap_ratio(const std::vector<double> &num, const std::vector<double> &den, int resamples,
                         uint64_t seed);

struct Paired {
    double mean = 0;            /* mean of a_i - b_i */
    Interval ci;                /* bootstrap 95 % of that mean */
    int wins = 0, ties = 0, losses = 0;   /* a_i > b_i, equal within tie_eps, a_i < b_i */
};

/* Paired comparison of a against b over the same episodes. */
Paired paired(const std::vector<double> &a, const std::vector<double> &b, int resamples, uint64_t seed,
              double tie_eps = 1e-9);

} // namespace t2

#endif
