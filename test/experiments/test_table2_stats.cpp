/* The statistics against hand-computed cases: nearest-rank quantiles, the
 * bootstrap interval of small samples whose resampling distribution is
 * known exactly, pooled ratios, and paired differences with win/tie/loss. */
#include <cmath>
#include <vector>

#include "stats.h"
#include "t2_test_util.h"

using namespace t2;

static void test_quantile(void **)
{
    const std::vector<double> s = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    assert_true(quantile_sorted(s, 0.025) == 1);   /* ceil(0.25) = 1st */
    assert_true(quantile_sorted(s, 0.5) == 5);     /* 5th */
    assert_true(quantile_sorted(s, 0.975) == 10);  /* ceil(9.75) = 10th */
    assert_true(quantile_sorted(s, 0.11) == 2);    /* ceil(1.1) = 2nd */
    const std::vector<double> t(40, 0.0);
    std::vector<double> u = t;
    u[39] = 1;   /* 40 values: the 0.975 quantile is the 39th, still 0 */
    assert_true(quantile_sorted(u, 0.975) == 0);
    u[38] = 1;
    assert_true(quantile_sorted(u, 0.975) == 1);
}

/* x = {0, 0, 1}: a resample's mean is k/3 with k ~ Binomial(3, 1/3):
 * P(0) = 8/27 = 0.296, P(<=1) = 20/27 = 0.741, P(<=2) = 26/27 = 0.963.
 * So the 2.5 % point is 0 and the 97.5 % point is 1 (a 90 % interval
 * would end at 2/3). */
static void test_bootstrap_exact(void **)
{
    const std::vector<double> x = {0, 0, 1};
    const Interval i = bootstrap_mean(x, 100000, 5);
    assert_true(i.lo == 0.0);
    assert_true(std::fabs(i.hi - 1.0) < 1e-12);
    /* x = {0, 1, 1}: P(mean = 0) = 1/27 = 0.037 > 0.025, so the interval
     * starts at 0 (a 90 % one would start at 1/3). */
    const std::vector<double> y = {0, 1, 1};
    const Interval j = bootstrap_mean(y, 100000, 6);
    assert_true(j.lo == 0.0);
    assert_true(std::fabs(j.hi - 1.0) < 1e-12);
    /* Constant data: the interval is the point; seeded: the same twice. */
    const Interval k = bootstrap_mean(std::vector<double>(7, 0.25), 2000, 1);
    assert_true(k.lo == 0.25 && k.hi == 0.25);
    const std::vector<double> z = {0.1, 0.5, 0.2, 0.9, 0.3, 0.35, 0.8};
    const Interval a = bootstrap_mean(z, 2000, 9), b = bootstrap_mean(z, 2000, 9);
    assert_true(a.lo == b.lo && a.hi == b.hi);
    assert_true(a.lo < 0.45 && a.hi > 0.45 && a.lo > 0.1 && a.hi < 0.9);
}

/* Ratio of sums, resampling episodes: num {1, 0, 3}, den {2, 2, 2}. The
 * pooled ratio of a resample is (sum of 3 draws from {1, 0, 3}) / 6; the
 * smallest is 0 with P = 1/27 > 0.025, the largest 9/6 = 1.5 with
 * P = 1/27 > 0.025. */
static void test_ratio(void **)
{
    const std::vector<double> num = {1, 0, 3}, den = {2, 2, 2};
    const Interval i = bootstrap_ratio(num, den, 100000, 3);
    assert_true(i.lo == 0.0);
    assert_true(std::fabs(i.hi - 1.5) < 1e-12);
    /* Different denominators weigh episodes: {1/1, 0/9} resamples give 1,
     * 0.1 (either order) or 0 -> the 97.5 % point is 1 (P = 1/4). */
    const Interval j = bootstrap_ratio({1, 0}, {1, 9}, 50000, 4);
    assert_true(j.lo == 0.0 && std::fabs(j.hi - 1.0) < 1e-12);
}

static void test_paired(void **)
{
    const std::vector<double> a = {0.5, 0.25, 0.75, 0.1, 0.3}, b = {0.25, 0.25, 0.5, 0.2, 0.3};
    const Paired p = paired(a, b, 5000, 11);
    /* differences 0.25, 0, 0.25, -0.1, 0: mean 0.08 */
    assert_true(std::fabs(p.mean - 0.08) < 1e-12);
    assert_int_equal(p.wins, 2);
    assert_int_equal(p.ties, 2);
    assert_int_equal(p.losses, 1);
    assert_true(p.ci.lo >= -0.1 - 1e-12 && p.ci.hi <= 0.25 + 1e-12 && p.ci.lo < 0.08 && p.ci.hi > 0.08);
    const Paired q = paired(b, a, 5000, 11);
    assert_true(std::fabs(q.mean + 0.08) < 1e-12);
    assert_int_equal(q.wins, 1);
    assert_int_equal(q.losses, 2);
    /* The paired interval is the bootstrap of the differences. */
    const Interval d = bootstrap_mean({0.25, 0, 0.25, -0.1, 0}, 5000, 11);
    assert_true(p.ci.lo == d.lo && p.ci.hi == d.hi);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quantile),
        cmocka_unit_test(test_bootstrap_exact),
        cmocka_unit_test(test_ratio),
        cmocka_unit_test(test_paired),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
