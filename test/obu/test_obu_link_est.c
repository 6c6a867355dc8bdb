/* The ego's packet error rate estimate: starts at the analytical prior and
 * converges to the true loss of a simulated link and follows one whose
 * loss changes; the forgetting weights match a hand computation;
 * reordered beacons count, duplicates do not. Seeded; the seed is printed. */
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
                    link_est_observe(&le, &l, seq, seq, LINK_EST_UNCOUNTED);
                else
                    link_est_start(&l, seq, seq, LINK_EST_UNCOUNTED);
                started = 1;
            }
        double per = link_est_per(&le, &l, prior);
        printf("true loss %.2f -> estimate %.3f (prior %.2f)\n", truth, per, prior);
        assert_true(fabs(per - truth) < 0.05);
    }
}

/* Feeds the beacons seq_from .. seq_to - 1 of a link that loses each with
 * probability loss (started on the first one received). */
static void feed(const link_est_t *le, link_est_link_t *l, int *started, cp_rng_t *rng, int seq_from,
                 int seq_to, double loss)
{
    for (int seq = seq_from; seq < seq_to; seq++) {
        if (cp_rng_uniform(rng) < loss)
            continue;
        if (*started)
            link_est_observe(le, l, seq, seq, LINK_EST_UNCOUNTED);
        else
            link_est_start(l, seq, seq, LINK_EST_UNCOUNTED);
        *started = 1;
    }
}

/* A link whose loss changes: 0.1 for 3000 beacons, then 0.5. With a memory
 * of 200 beacons the estimate has left the old loss within 100 beacons and
 * sits at the new one after 1000 (the old regime then weighs e^-5);
 * without forgetting it would still read about 0.2. The step back down
 * (0.5 -> 0.05) likewise. */
static void test_tracks_a_changing_link(void **state)
{
    (void)state;
    link_est_t le;
    link_est_init(&le, 10.0, 200.0);
    cp_rng_t rng;
    cp_rng_seed(&rng, seed + 1);
    link_est_link_t l;
    int started = 0;
    feed(&le, &l, &started, &rng, 0, 3000, 0.1);
    double before = link_est_per(&le, &l, 0.3);
    feed(&le, &l, &started, &rng, 3000, 3100, 0.5);
    double soon = link_est_per(&le, &l, 0.3);
    feed(&le, &l, &started, &rng, 3100, 4000, 0.5);
    double after = link_est_per(&le, &l, 0.3);
    feed(&le, &l, &started, &rng, 4000, 5000, 0.05);
    double back = link_est_per(&le, &l, 0.3);
    printf("loss 0.10 -> %.3f; 0.50 after 100 beacons %.3f, after 1000 %.3f; 0.05 after 1000 %.3f\n", before,
           soon, after, back);
    assert_true(fabs(before - 0.1) < 0.06);
    assert_true(soon > before + 0.08);
    assert_true(fabs(after - 0.5) < 0.1);
    assert_true(fabs(back - 0.05) < 0.04);
}

/* The forgetting weights, worked out by hand: memory 4 (forget 3/4), every
 * second beacon lost. Each received beacon after the first spans two
 * sequence numbers: expected_n = (3/4)^2 expected + 2, received_n =
 * (3/4)^2 received + 1, whose fixed points are 32/7 and 16/7, so the
 * estimate (no prior) tends to 1/2 geometrically; after the first beacon
 * alone it is 0, after the second (expected 9/16 + 2, received 9/16 + 1)
 * 1 / (41/16) = 16/41. */
static void test_forgetting_weights(void **state)
{
    (void)state;
    link_est_t le;
    link_est_init(&le, 0.0, 4.0);
    link_est_link_t l;
    link_est_start(&l, 0, 0, LINK_EST_UNCOUNTED);
    assert_true(fabs(link_est_per(&le, &l, 0.9) - 0.0) < 1e-12);
    link_est_observe(&le, &l, 2, 1, LINK_EST_UNCOUNTED);
    assert_true(fabs(link_est_per(&le, &l, 0.9) - 16.0 / 41.0) < 1e-12);
    for (int seq = 4; seq < 400; seq += 2)
        link_est_observe(&le, &l, seq, seq, LINK_EST_UNCOUNTED);
    assert_true(fabs(l.expected_eff - 32.0 / 7.0) < 1e-9);
    assert_true(fabs(l.received_eff - 16.0 / 7.0) < 1e-9);
    assert_true(fabs(link_est_per(&le, &l, 0.9) - 0.5) < 1e-9);
}

static void test_reorder_and_duplicates(void **state)
{
    (void)state;
    link_est_t le;
    link_est_init(&le, 0.0, 1e9);
    link_est_link_t l;
    link_est_start(&l, 100, 0, LINK_EST_UNCOUNTED);
    link_est_observe(&le, &l, 102, 1, LINK_EST_UNCOUNTED);
    link_est_observe(&le, &l, 101, 2, LINK_EST_UNCOUNTED);     /* late: a delivery */
    link_est_observe(&le, &l, 101, 3, LINK_EST_UNCOUNTED);     /* again: a duplicate */
    link_est_observe(&le, &l, 104, 4, LINK_EST_UNCOUNTED);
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
        cmocka_unit_test(test_tracks_a_changing_link),
        cmocka_unit_test(test_forgetting_weights),
        cmocka_unit_test(test_reorder_and_duplicates),
    };
    return cmocka_run_group_tests_name("obu_link_est", tests, NULL, NULL);
}
