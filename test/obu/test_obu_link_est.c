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
    static link_est_t le;
    link_est_init(&le, 10.0, 1000.0);
    const double prior = 0.05;
    assert_true(fabs(link_est_per(&le, link_est_find(&le, 3), prior) - prior) < 1e-12);
    cp_rng_t rng;
    cp_rng_seed(&rng, seed);
    for (double truth = 0.1; truth < 0.65; truth += 0.25) {
        link_est_init(&le, 10.0, 1000.0);
        link_est_entry_t *e = NULL;
        for (int seq = 0; seq < 5000; seq++)
            if (cp_rng_uniform(&rng) >= truth)
                e = link_est_observe(&le, 3, seq, seq);
        double per = link_est_per(&le, e, prior);
        printf("true loss %.2f -> estimate %.3f (prior %.2f)\n", truth, per, prior);
        assert_true(fabs(per - truth) < 0.05);
    }
}

static void test_reorder_and_duplicates(void **state)
{
    (void)state;
    static link_est_t le;
    link_est_init(&le, 0.0, 1e9);
    link_est_entry_t *e = link_est_observe(&le, 8, 100, 0);
    (void)link_est_observe(&le, 8, 102, 1);
    (void)link_est_observe(&le, 8, 101, 2);     /* late: a delivery */
    (void)link_est_observe(&le, 8, 101, 3);     /* again: a duplicate */
    (void)link_est_observe(&le, 8, 104, 4);
    int expected, received;
    link_est_counts(e, &expected, &received);
    assert_int_equal(expected, 5);
    assert_int_equal(received, 4);
    assert_int_equal(e->duplicates, 1);
    assert_true(fabs(link_est_per(&le, e, 0.5) - 0.2) < 1e-6);
}

static void test_table_full(void **state)
{
    (void)state;
    static link_est_t le;
    link_est_init(&le, 1.0, 100.0);
    for (int id = 0; id < OBU_MAX_NEIGHBOURS; id++)
        assert_non_null(link_est_observe(&le, id, 0, 0));
    assert_null(link_est_observe(&le, 999, 0, 0));
    assert_int_equal(le.table_full, 1);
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
        cmocka_unit_test(test_table_full),
    };
    return cmocka_run_group_tests_name("obu_link_est", tests, NULL, NULL);
}
