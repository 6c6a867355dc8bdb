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

/* A link whose loss changes: 0.1 for 3000 beacons, then 0.5. With a memory
 * of 200 beacons the estimate has left the old loss within 100 beacons and
 * sits at the new one after 1000 (the old regime then weighs e^-5 of the
 * total); without forgetting it would still read about 0.23. The reverse
 * step (0.5 -> 0.05) likewise. */
static void test_tracks_a_changing_link(void **state)
{
    (void)state;
    static link_est_t le;
    link_est_init(&le, 10.0, 200.0);
    cp_rng_t rng;
    cp_rng_seed(&rng, seed + 1);
    link_est_entry_t *e = NULL;
    int seq = 0;
    for (; seq < 3000; seq++)
        if (cp_rng_uniform(&rng) >= 0.1)
            e = link_est_observe(&le, 4, seq, seq);
    double before = link_est_per(&le, e, 0.3);
    for (int n = 0; n < 100; n++, seq++)
        if (cp_rng_uniform(&rng) >= 0.5)
            e = link_est_observe(&le, 4, seq, seq);
    double soon = link_est_per(&le, e, 0.3);
    for (int n = 0; n < 900; n++, seq++)
        if (cp_rng_uniform(&rng) >= 0.5)
            e = link_est_observe(&le, 4, seq, seq);
    double after = link_est_per(&le, e, 0.3);
    for (int n = 0; n < 1000; n++, seq++)
        if (cp_rng_uniform(&rng) >= 0.05)
            e = link_est_observe(&le, 4, seq, seq);
    double back = link_est_per(&le, e, 0.3);
    printf("loss 0.10 -> %.3f; 0.50 after 100 beacons %.3f, after 1000 %.3f; 0.05 after 1000 %.3f\n", before,
           soon, after, back);
    assert_true(fabs(before - 0.1) < 0.06);
    assert_true(soon > before + 0.08);
    assert_true(fabs(after - 0.5) < 0.1);
    assert_true(fabs(back - 0.05) < 0.04);
}

/* The forgetting weights, worked out by hand: memory 4 (forget 3/4), every
 * second beacon lost. Each received beacon after the first spans two
 * sequence numbers: expected_n = 3/4^2 * expected + 2, received_n =
 * 9/16 * received + 1, whose fixed points are 32/7 and 16/7, so the
 * estimate (no prior) tends to 1/2 geometrically; after the first beacon
 * alone it is 0, after the second (expected 9/16 + 2, received 9/16 + 1)
 * 1 / (41/16) = 16/41. */
static void test_forgetting_weights(void **state)
{
    (void)state;
    static link_est_t le;
    link_est_init(&le, 0.0, 4.0);
    link_est_entry_t *e = link_est_observe(&le, 2, 0, 0);
    assert_true(fabs(link_est_per(&le, e, 0.9) - 0.0) < 1e-12);
    (void)link_est_observe(&le, 2, 2, 1);
    assert_true(fabs(link_est_per(&le, e, 0.9) - 16.0 / 41.0) < 1e-12);
    for (int seq = 4; seq < 400; seq += 2)
        (void)link_est_observe(&le, 2, seq, seq);
    assert_true(fabs(e->expected_eff - 32.0 / 7.0) < 1e-9);
    assert_true(fabs(e->received_eff - 16.0 / 7.0) < 1e-9);
    assert_true(fabs(link_est_per(&le, e, 0.9) - 0.5) < 1e-9);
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
        cmocka_unit_test(test_tracks_a_changing_link),
        cmocka_unit_test(test_forgetting_weights),
        cmocka_unit_test(test_reorder_and_duplicates),
        cmocka_unit_test(test_table_full),
    };
    return cmocka_run_group_tests_name("obu_link_est", tests, NULL, NULL);
}
