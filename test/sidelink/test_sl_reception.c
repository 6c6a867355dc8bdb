/* Error attribution of docs/sidelink.md: HD before SEN before PRO
 * before COL, interference summed over overlapping sub-channels only. With
 * sigma = 0 the received powers are exact, so each case is deterministic
 * except the BLER draw. */
#include "sl_test.h"

#include "bler.h"
#include "grid.h"
#include "pathloss.h"
#include "reception.h"

static sl_grid_t grid;

static sl_rx_cfg_t cfg0(double sigma)
{
    return (sl_rx_cfg_t){.grid = &grid, .sensing_dbm = -90.5, .sigma_db = sigma, .pl = NULL};
}

/* Distance at which P_t - PL(d) equals target dBm (PL increasing in d). */
static double dist_for_rx(double pt, double target)
{
    double lo = 3, hi = 5000;
    for (int i = 0; i < 100; i++) {
        double mid = 0.5 * (lo + hi);
        if (pt - sl_pathloss_db(mid) > target)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

static int setup(void **state)
{
    (void)state;
    return sl_grid_init(&grid, 10, 4);
}

static void test_order_hd_first(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 1);
    sl_rx_cfg_t c = cfg0(3.0);
    sl_tx_t tx[2] = {{20, 0, 1}, {20, 0, 1}};
    double d[2] = {2000.0, 10.0};   /* far away (SEN) and a strong interferer */
    /* a transmitting receiver loses everything to HD, even when it would be SEN */
    for (int i = 0; i < 100; i++)
        assert_int_equal(sl_rx_decide(&c, tx, 2, 0, d, 1, &r, NULL), SL_RX_HD);
    /* below P_sen is SEN even with a colliding interferer */
    for (int i = 0; i < 100; i++)
        assert_int_equal(sl_rx_decide(&c, tx, 2, 0, d, 0, &r, NULL), SL_RX_SEN);
}

static void test_sen_threshold(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 2);
    sl_rx_cfg_t c = cfg0(0.0);
    sl_tx_t tx[1] = {{20, 0, 1}};
    double d[1];
    sl_rx_info_t info;
    d[0] = dist_for_rx(20, -90.6);
    assert_int_equal(sl_rx_decide(&c, tx, 1, 0, d, 0, &r, &info), SL_RX_SEN);
    assert_near(info.rx_dbm, -90.6, 1e-6);
    d[0] = dist_for_rx(20, -90.4);
    assert_true(sl_rx_decide(&c, tx, 1, 0, d, 0, &r, &info) != SL_RX_SEN);
    /* With shadowing, the SEN fraction follows Phi((P_sen - mu)/sigma). */
    c = cfg0(3.0);
    d[0] = dist_for_rx(20, -90.5);   /* mu = P_sen: half below */
    int sen = 0;
    for (int i = 0; i < 20000; i++)
        sen += sl_rx_decide(&c, tx, 1, 0, d, 0, &r, NULL) == SL_RX_SEN;
    assert_near(sen / 20000.0, 0.5, 0.015);
}

static void test_pro_fraction(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 3);
    sl_rx_cfg_t c = cfg0(0.0);
    sl_tx_t tx[1] = {{20, 0, 1}};
    /* P_r = -89 dBm: SNR = 12.99 dB, BLER(r0.7) = 0.0122 */
    double d[1] = {dist_for_rx(20, -89.0)};
    double expect = sl_bler(SL_BLER_R07, -89.0 - grid.noise_dbm);
    int pro = 0, ok = 0;
    const int n = 50000;
    for (int i = 0; i < n; i++) {
        sl_rx_outcome_t o = sl_rx_decide(&c, tx, 1, 0, d, 0, &r, NULL);
        pro += o == SL_RX_PRO;
        ok += o == SL_RX_OK;
    }
    assert_int_equal(pro + ok, n);   /* no other cause without interferers */
    assert_near((double)pro / n, expect, 3.0 * sqrt(expect / n) + 1e-4);
    /* close range: the 1e-4 floor */
    d[0] = 50.0;
    pro = 0;
    for (int i = 0; i < n; i++)
        pro += sl_rx_decide(&c, tx, 1, 0, d, 0, &r, NULL) == SL_RX_PRO;
    assert_true(pro <= 20);
}

static void test_collision_and_overlap(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 4);
    sl_rx_cfg_t c = cfg0(0.0);
    sl_rx_info_t info;
    /* wanted at 100 m, interferer at 60 m on the same sub-channel:
     * SINR < -2 dB, BLER 1: always COL (never PRO, which interference-free
     * would be 1e-4... unless the draw falls below that). */
    sl_tx_t tx[3] = {{20, 1, 1}, {20, 1, 1}, {20, 2, 1}};
    double d[3] = {100.0, 60.0, 20.0};
    int col = 0;
    for (int i = 0; i < 2000; i++) {
        sl_rx_outcome_t o = sl_rx_decide(&c, tx, 2, 0, d, 0, &r, &info);
        col += o == SL_RX_COL;
        assert_true(o == SL_RX_COL || o == SL_RX_PRO);
    }
    assert_true(col >= 1995);
    assert_int_equal(info.n_interferers, 1);
    /* A strong transmission on another sub-channel does not interfere. */
    sl_tx_t tx2[2] = {{20, 1, 1}, {20, 2, 1}};
    double d2[2] = {100.0, 20.0};
    for (int i = 0; i < 500; i++)
        assert_true(sl_rx_decide(&c, tx2, 2, 0, d2, 0, &r, &info) != SL_RX_COL);
    assert_int_equal(info.n_interferers, 0);
    /* A two-sub-channel interferer overlapping half of a two-sub-channel
     * packet counts with half its power. */
    sl_tx_t tx3[2] = {{20, 0, 2}, {20, 1, 2}};
    double d3[2] = {100.0, 1000.0};
    (void)sl_rx_decide(&c, tx3, 2, 0, d3, 0, &r, &info);
    double noise = sl_grid_noise_dbm(&grid, 2);
    double pr = 20 - sl_pathloss_db(100.0);
    double ii = 0.5 * pow(10.0, (20 - sl_pathloss_db(1000.0)) / 10.0);
    assert_near(info.sinr_db, pr - 10 * log10(pow(10.0, noise / 10.0) + ii), 1e-3);
}

static void test_interference_summed(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 5);
    sl_rx_cfg_t c = cfg0(0.0);
    sl_rx_info_t one, two;
    /* Interferers 900 m away dominate the noise; two of them lower the SINR
     * by 10 log10(2) against one (noise included). */
    sl_tx_t tx[3] = {{20, 0, 1}, {20, 0, 1}, {20, 0, 1}};
    double d[3] = {80.0, 300.0, 300.0};
    (void)sl_rx_decide(&c, tx, 2, 0, d, 0, &r, &one);
    (void)sl_rx_decide(&c, tx, 3, 0, d, 0, &r, &two);
    assert_int_equal(one.n_interferers, 1);
    assert_int_equal(two.n_interferers, 2);
    double n = pow(10.0, grid.noise_dbm / 10.0), i1 = pow(10.0, (20 - sl_pathloss_db(300.0)) / 10.0);
    assert_near(one.sinr_db - two.sinr_db, 10 * log10((n + 2 * i1) / (n + i1)), 1e-3);
    assert_string_equal(sl_rx_outcome_name(SL_RX_COL), "col");
    assert_string_equal(sl_rx_outcome_name(SL_RX_NOUTCOMES), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_hd_first),     cmocka_unit_test(test_sen_threshold),
        cmocka_unit_test(test_pro_fraction),       cmocka_unit_test(test_collision_and_overlap),
        cmocka_unit_test(test_interference_summed),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
