/* Bootstrap and paired statistics (stats.h). */
#include "stats.h"

#include <algorithm>
#include <cmath>

#include "c_deps.h"

namespace t2 {

double quantile_sorted(const std::vector<double> &s, double q)
{
    if (s.empty())
        return 0.0;
    const double r = std::ceil(q * static_cast<double>(s.size()) - 1e-9);
    const std::size_t k = r < 1.0 ? 0 : std::min(s.size() - 1, static_cast<std::size_t>(r) - 1);
    return s[k];
}

namespace {

template <class Stat>
Interval bootstrap(std::size_t n, int resamples, uint64_t seed, Stat stat)
{
    Interval out;
    if (n == 0 || resamples < 1)
        return out;
    cp_rng_t r;
    cp_rng_seed(&r, seed);
    std::vector<std::size_t> idx(n);
    std::vector<double> vals(static_cast<std::size_t>(resamples));
    for (int b = 0; b < resamples; ++b) {
        for (std::size_t i = 0; i < n; ++i)
            idx[i] = static_cast<std::size_t>(cp_rng_range(&r, 0, static_cast<int64_t>(n) - 1));
        vals[static_cast<std::size_t>(b)] = stat(idx);
    }
    std::sort(vals.begin(), vals.end());
    out.lo = quantile_sorted(vals, 0.025);
    out.hi = quantile_sorted(vals, 0.975);
    return out;
}

} // namespace

Interval bootstrap_mean(const std::vector<double> &x, int resamples, uint64_t seed)
{
    return bootstrap(x.size(), resamples, seed, [&x](const std::vector<std::size_t> &idx) {
        double s = 0;
        for (std::size_t i : idx)
            s += x[i];
        return s / static_cast<double>(idx.size());
    });
}

Interval bootstrap_ratio(const std::vector<double> &num, const std::vector<double> &den, int resamples,
                         uint64_t seed)
{
    return bootstrap(std::min(num.size(), den.size()), resamples, seed, [&](const std::vector<std::size_t> &idx) {
        double a = 0, b = 0;
        for (std::size_t i : idx) {
            a += num[i];
            b += den[i];
        }
        return b > 0 ? a / b : 0.0;
    });
}

Paired paired(const std::vector<double> &a, const std::vector<double> &b, int resamples, uint64_t seed,
              double tie_eps)
{
    Paired p;
    const std::size_t n = std::min(a.size(), b.size());
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i) {
        d[i] = a[i] - b[i];
        if (std::fabs(d[i]) <= tie_eps)
            ++p.ties;
        else if (d[i] > 0)
            ++p.wins;
        else
            ++p.losses;
        p.mean += d[i];
    }
    if (n)
        p.mean /= static_cast<double>(n);
    p.ci = bootstrap_mean(d, resamples, seed);
    return p;
}

} // namespace t2
