/* Path loss, BLER, TBS and grid at the reference points of
 * docs/sidelink.md. Expected path-loss values were
 * computed by hand from its path-loss formulas. */
#include "sl_test.h"

#include "bler.h"
#include "cp_err.h"
#include "grid.h"
#include "pathloss.h"
#include "tbs.h"

static void test_pathloss_reference(void **state)
{
    (void)state;
    assert_near(sl_pathloss_breakpoint_m(), 177.3, 1e-9);
    assert_near(sl_pathloss_db(0.0), 57.3948, 1e-3);      /* clamped at 3 m */
    assert_near(sl_pathloss_db(3.0), 57.3948, 1e-3);
    assert_near(sl_pathloss_db(-3.0), 57.3948, 1e-3);
    assert_near(sl_pathloss_db(50.0), 81.8317, 1e-3);     /* free-space floor */
    assert_near(sl_pathloss_db(100.0), 87.8523, 1e-3);    /* floor, just */
    assert_near(sl_pathloss_db(150.0), 91.8290, 1e-3);    /* WINNER+ below d_BP */
    assert_near(sl_pathloss_db(300.0), 102.6354, 1e-3);   /* above d_BP */
    assert_near(sl_pathloss_db(500.0), 111.5093, 1e-3);
    assert_near(sl_pathloss_db(1000.0), 123.5505, 1e-3);
    /* The floor dominates below about 102 m: free space at 101, WINNER at 103. */
    double f101 = 20 * log10(101.0) + 46.4 + 20 * log10(5.91 / 5.0);
    assert_near(sl_pathloss_db(101.0), f101, 1e-9);
    assert_true(sl_pathloss_db(103.0) > 20 * log10(103.0) + 46.4 + 20 * log10(5.91 / 5.0));
}

static void test_pathloss_fast_table(void **state)
{
    (void)state;
    static sl_pl_table_t t;
    sl_pathloss_table_init(&t);
    for (double d = 0.0; d < 5000.0; d += 7.3)
        assert_near(sl_pathloss_fast_db(&t, d), sl_pathloss_db(d), 0.02);
}

static void test_shadowing_moments(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 7);
    double s = 0, s2 = 0;
    const int n = 200000;
    for (int i = 0; i < n; i++) {
        double x = sl_shadowing_db(&r, 3.0);
        s += x;
        s2 += x * x;
    }
    assert_near(s / n, 0.0, 0.03);
    assert_near(sqrt(s2 / n), 3.0, 0.03);
    /* the table draw: same moments and the same tail mass beyond 2 sigma */
    static sl_pl_table_t t;
    sl_pathloss_table_init(&t);
    s = s2 = 0;
    int tail = 0, far = 0;
    for (int i = 0; i < n; i++) {
        double x = sl_shadowing_fast_db(&t, &r, 3.0);
        s += x;
        s2 += x * x;
        tail += x > 6.0;
        far += fabs(x) > 10.5;   /* beyond 3.5 sigma: drawn exactly */
    }
    assert_near(s / n, 0.0, 0.03);
    assert_near(sqrt(s2 / n), 3.0, 0.03);
    assert_near((double)tail / n, 0.02275, 0.0015);   /* 1 - Phi(2) */
    assert_true(far > 20 && far < 150);               /* 2 (1 - Phi(3.5)) n = 93 */
}

static void test_bler_points(void **state)
{
    (void)state;
    /* Table points (section 2.1) */
    assert_near(sl_bler(SL_BLER_R07, -2.0), 1.0, 1e-12);
    assert_near(sl_bler(SL_BLER_R07, 4.0), 0.7, 1e-12);
    assert_near(sl_bler(SL_BLER_R07, 8.0), 0.13, 1e-12);
    assert_near(sl_bler(SL_BLER_R07, 14.0), 0.007, 1e-12);
    assert_near(sl_bler(SL_BLER_R07, 20.0), 1e-3, 1e-12);
    assert_near(sl_bler(SL_BLER_R05, 0.0), 0.9, 1e-12);
    assert_near(sl_bler(SL_BLER_R05, 6.0), 0.09, 1e-12);
    assert_near(sl_bler(SL_BLER_R05, 10.0), 0.002, 1e-12);
    /* linear interpolation in the linear domain */
    assert_near(sl_bler(SL_BLER_R07, 3.0), 0.8, 1e-12);
    assert_near(sl_bler(SL_BLER_R07, 7.0), 0.265, 1e-12);
    assert_near(sl_bler(SL_BLER_R05, 5.0), 0.195, 1e-12);
    /* outside the table */
    assert_near(sl_bler(SL_BLER_R07, -10.0), 1.0, 1e-12);
    assert_near(sl_bler(SL_BLER_R07, 20.5), 1e-4, 1e-12);
    assert_near(sl_bler(SL_BLER_R05, 40.0), 1e-4, 1e-12);
    assert_near(sl_bler(SL_BLER_R05, NAN), 1.0, 1e-12);
    assert_near(sl_bler((sl_bler_curve_t)7, 10.0), 1.0, 1e-12);
    /* monotone non-increasing */
    for (int c = 0; c < SL_BLER_NCURVES; c++)
        for (double x = -4.0; x < 24.0; x += 0.05)
            assert_true(sl_bler((sl_bler_curve_t)c, x + 0.05) <= sl_bler((sl_bler_curve_t)c, x) + 1e-15);
}

static void test_tbs_table(void **state)
{
    (void)state;
    /* section 1.1: smallest PRB count with TBS >= 1520 bits */
    assert_int_equal(sl_tbs_bits(5, 18), 1544);
    assert_int_equal(sl_tbs_bits(7, 13), 1608);
    assert_int_equal(sl_tbs_bits(9, 10), 1544);
    assert_int_equal(sl_tbs_bits(11, 9), 1544);
    assert_int_equal(sl_tbs_bits(7, 12), 1480);
    assert_int_equal(sl_tbs_min_prb(5, 1520), 18);
    assert_int_equal(sl_tbs_min_prb(7, 1520), 13);
    assert_int_equal(sl_tbs_min_prb(9, 1520), 10);
    assert_int_equal(sl_tbs_min_prb(11, 1520), 9);
    assert_int_equal(sl_tbs_itbs(10), 10);
    assert_int_equal(sl_tbs_itbs(11), 10);
    assert_int_equal(sl_tbs_itbs(28), 26);
    assert_int_equal(sl_tbs_qm(10), 2);
    assert_int_equal(sl_tbs_qm(28), 4);   /* Q'm = min(4, Qm) */
    assert_int_equal(sl_tbs_bits(29, 10), CP_ERR_RANGE);
    assert_int_equal(sl_tbs_bits(9, 0), CP_ERR_RANGE);
    assert_int_equal(sl_tbs_bits(9, 26), CP_ERR_RANGE);
    /* 14.1.1.4C: largest 2^a 3^b 5^c */
    assert_int_equal(sl_pssch_prb(1, 12, 1), 10);
    assert_int_equal(sl_pssch_prb(1, 12, 0), 12);
    assert_int_equal(sl_pssch_prb(1, 13, 0), 12);   /* 13 is not 2^a3^b5^c */
    assert_int_equal(sl_pssch_prb(2, 14, 1), 25);
    assert_int_equal(sl_pssch_prb(4, 12, 1), 45);
}

static void test_grid_presets(void **state)
{
    (void)state;
    sl_grid_t g;
    assert_int_equal(sl_grid_init(&g, 10, 4), 0);
    assert_int_equal(g.n_subch, 4);
    assert_int_equal(g.slot_bits, 1544);
    assert_int_equal(g.curve, SL_BLER_R07);
    assert_near(g.noise_dbm, -101.99, 0.005);
    assert_int_equal(sl_grid_slots(&g, 190), 1);
    assert_int_equal(sl_grid_slots(&g, 193), 1);
    assert_int_equal(sl_grid_slots(&g, 194), 2);
    assert_int_equal(sl_grid_slots(&g, 1200), 7);
    assert_int_equal(sl_grid_slots(&g, 0), 1);
    assert_true(sl_grid_noise_dbm(&g, 4) > g.noise_dbm + 6.0);
    assert_int_equal(sl_grid_init(&g, 10, 2), 0);
    assert_int_equal(g.slot_bits, 1672);
    assert_int_equal(g.curve, SL_BLER_R05);
    assert_near(g.noise_dbm, -101.20, 0.005);
    assert_int_equal(sl_grid_init(&g, 20, 4), 0);
    assert_int_equal(g.n_subch, 8);
    assert_int_equal(g.n_rb, 100);
    assert_near(g.noise_dbm, -101.99, 0.005);
    assert_int_equal(sl_grid_init(&g, 15, 4), CP_ERR_RANGE);
    assert_int_equal(sl_grid_init(&g, 10, 3), CP_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pathloss_reference), cmocka_unit_test(test_pathloss_fast_table),
        cmocka_unit_test(test_shadowing_moments),  cmocka_unit_test(test_bler_points),
        cmocka_unit_test(test_tbs_table),          cmocka_unit_test(test_grid_presets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
