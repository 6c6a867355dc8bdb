/* The ego's packet error rate estimate: starts at the analytical prior and
 * converges to the true loss of a simulated link; reordered beacons count,
 * duplicates do not. Seeded; the seed is printed. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <cmocka.h>

#include "cp_rng.h"
#include "link_est.h"

static uint64_t seed = 99;

static void test_prior_then_convergence(void **state)
{
    (void)state;
    link_est_t le;
    link_est_init(&le, 10.0, 1000.0);
    const double prior = 0.05;
    assert_true(fabs(link_est_per(&le, NULL, prior) - prior) < 1e-12);
    cp_rng_t rng;
    cp_rng_seed(&rng, seed);
    for (double truth = 0.1; truth < 0.65; truth += 0.25) {
        link_est_link_t l;
        int started = 0;
        for (int seq = 0; seq < 5000; seq++)
            if (cp_rng_uniform(&rng) >= truth) {
                if (started)
                    link_est_observe(&le, &l, seq, seq);
                else
                    link_est_start(&l, seq, seq);
                started = 1;
            }
        double per = link_est_per(&le, &l, prior);
        printf("true loss %.2f -> estimate %.3f (prior %.2f)\n", truth, per, prior);
        assert_true(fabs(per - truth) < 0.05);
    }
}

static void test_reorder_and_duplicates(void **state)
{
    (void)state;
    link_est_t le;
    link_est_init(&le, 0.0, 1e9);
    link_est_link_t l;
    link_est_start(&l, 100, 0);
    link_est_observe(&le, &l, 102, 1);
    link_est_observe(&le, &l, 101, 2);     /* late: a delivery */
    link_est_observe(&le, &l, 101, 3);     /* again: a duplicate */
    link_est_observe(&le, &l, 104, 4);
    int expected, received;
    link_est_counts(&l, &expected, &received);
    assert_int_equal(expected, 5);
    assert_int_equal(received, 4);
    assert_int_equal(l.duplicates, 1);
    assert_true(fabs(link_est_per(&le, &l, 0.5) - 0.2) < 1e-6);
}

int main(void)
{
    const char *s = getenv("CP_TEST_SEED");
    if (s)
        seed = strtoull(s, NULL, 10);
    printf("seed %llu (CP_TEST_SEED)\n", (unsigned long long)seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_prior_then_convergence),
        cmocka_unit_test(test_reorder_and_duplicates),
    };
    return cmocka_run_group_tests_name("obu_link_est", tests, NULL, NULL);
}
