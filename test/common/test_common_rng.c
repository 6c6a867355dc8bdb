/* Explicit PRNG state: same seed, same stream; distributions have the right
 * first moments (loose bounds: 200k samples, several sigma). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "cp_rng.h"

static void test_reproducible(void **state)
{
    (void)state;
    cp_rng_t a, b;
    cp_rng_seed(&a, 42);
    cp_rng_seed(&b, 42);
    for (int i = 0; i < 1000; i++)
        assert_true(cp_rng_u64(&a) == cp_rng_u64(&b));
    cp_rng_seed(&b, 43);
    assert_true(cp_rng_u64(&a) != cp_rng_u64(&b));
}

static void test_moments(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 7);
    const int n = 200000;
    double su = 0, sn = 0, sn2 = 0, se = 0, sb = 0;
    int64_t lo = 0, hi = 0;
    for (int i = 0; i < n; i++) {
        double u = cp_rng_uniform(&r);
        assert_true(u >= 0.0 && u < 1.0);
        su += u;
        double z = cp_rng_normal(&r);
        sn += z;
        sn2 += z * z;
        se += cp_rng_exponential(&r, 20.0);
        sb += cp_rng_beta(&r, 2.0, 8.0);
        int64_t k = cp_rng_range(&r, -3, 3);
        assert_true(k >= -3 && k <= 3);
        lo += (k == -3);
        hi += (k == 3);
    }
    assert_true(su / n > 0.495 && su / n < 0.505);
    assert_true(sn / n > -0.01 && sn / n < 0.01);
    assert_true(sn2 / n > 0.98 && sn2 / n < 1.02);
    assert_true(se / n > 19.7 && se / n < 20.3);
    assert_true(sb / n > 0.197 && sb / n < 0.203); /* mean a/(a+b) = 0.2 */
    assert_true(lo > n / 7 - 1500 && lo < n / 7 + 1500);
    assert_true(hi > n / 7 - 1500 && hi < n / 7 + 1500);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reproducible),
        cmocka_unit_test(test_moments),
    };
    return cmocka_run_group_tests_name("common_rng", tests, NULL, NULL);
}
