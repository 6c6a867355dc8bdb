/* The offline highway: determinism for a fixed seed (and a different
 * result for another seed), and bad configurations. The validation against
 * the model is test_sl_validation (label scenario). */
#include "sl_test.h"

#include "cp_err.h"
#include "highway_sim.h"

static sl_hw_state_t st;   /* a few MB */

static void small_cfg(sl_hw_cfg_t *c, uint64_t seed)
{
    sl_hw_cfg_default(c);
    c->density = 0.1;
    c->road_m = 1500;
    c->lanes = 2;
    c->duration_s = 1.5;
    c->warmup_s = 1.0;
    c->seed = seed;
}

static void test_determinism(void **state)
{
    (void)state;
    sl_hw_cfg_t c;
    static sl_hw_result_t a, b, d;
    small_cfg(&c, 42);
    print_message("seed %llu\n", (unsigned long long)c.seed);
    assert_int_equal(sl_hw_run(&c, &st, &a), 0);
    assert_int_equal(sl_hw_run(&c, &st, &b), 0);
    assert_memory_equal(&a, &b, sizeof a);
    assert_true(a.packets > 1000);
    assert_true(a.selections > 0);
    c.seed = 43;
    assert_int_equal(sl_hw_run(&c, &st, &d), 0);
    assert_true(memcmp(&a.out, &d.out, sizeof a.out) != 0);
    /* every pair is counted once, with one outcome */
    for (int bin = 0; bin < SL_HW_NBINS; bin++) {
        int64_t s = 0;
        for (int o = 0; o < SL_RX_NOUTCOMES; o++)
            s += a.out[bin][o];
        assert_int_equal(s, a.n[bin]);
    }
    double pdr, hd, sen, pro, col;
    sl_hw_bin_ratios(&a, 0, &pdr, &hd, &sen, &pro, &col);
    assert_near(pdr + hd + sen + pro + col, 1.0, 1e-12);
}

static void test_bandwidth_20mhz(void **state)
{
    (void)state;
    /* 20 MHz doubles the sub-channels: the same traffic loads half the
     * channel and collides less. */
    sl_hw_cfg_t c;
    static sl_hw_result_t r10, r20;
    small_cfg(&c, 5);
    c.density = 0.3;
    assert_int_equal(sl_hw_run(&c, &st, &r10), 0);
    c.bandwidth_mhz = 20;
    assert_int_equal(sl_hw_run(&c, &st, &r20), 0);
    print_message("CBR 10 MHz %.3f, 20 MHz %.3f\n", r10.cbr, r20.cbr);
    assert_true(r20.cbr < 0.75 * r10.cbr);
    int64_t col10 = 0, col20 = 0;
    for (int b = 0; b < SL_HW_NBINS; b++) {
        col10 += r10.out[b][SL_RX_COL];
        col20 += r20.out[b][SL_RX_COL];
    }
    assert_true(col20 < col10);
}

static void test_two_threads_same_result(void **state)
{
    (void)state;
    /* the reception side has its own generator per block, so moving it to
     * a second thread changes nothing */
    sl_hw_cfg_t c;
    static sl_hw_result_t a, b;
    small_cfg(&c, 7);
    assert_int_equal(sl_hw_run(&c, &st, &a), 0);
    c.threads = 2;
    assert_int_equal(sl_hw_run(&c, &st, &b), 0);
    assert_memory_equal(a.n, b.n, sizeof a.n);
    assert_memory_equal(a.out, b.out, sizeof a.out);
    assert_int_equal(a.packets, b.packets);
    assert_true(a.n[4] > 0);
}

static void test_harq(void **state)
{
    (void)state;
    /* one blind retransmission: about twice the sub-channel slots on the
     * air, and a packet is lost only where both attempts fail, so far
     * receivers (SEN, PRO dominated) gain clearly */
    sl_hw_cfg_t c;
    static sl_hw_result_t r0, r1;
    small_cfg(&c, 11);
    c.duration_s = 3.0;
    assert_int_equal(sl_hw_run(&c, &st, &r0), 0);
    c.harq = 1;
    assert_int_equal(sl_hw_run(&c, &st, &r1), 0);
    print_message("occupancy %.3f -> %.3f, retx %lld of %lld\n", r0.occupancy, r1.occupancy,
                  (long long)r1.retx, (long long)r1.packets);
    assert_int_equal(r0.retx, 0);
    assert_true(r1.retx > 0.95 * (double)r1.packets);
    assert_true(r1.occupancy > 1.8 * r0.occupancy && r1.occupancy < 2.2 * r0.occupancy);
    double p0, p1, x;
    sl_hw_bin_ratios(&r0, 18, &p0, &x, &x, &x, &x);   /* 450 m */
    sl_hw_bin_ratios(&r1, 18, &p1, &x, &x, &x, &x);
    print_message("PDR at 450 m %.3f -> %.3f\n", p0, p1);
    assert_true(p1 > p0 + 0.05);
    for (int bin = 0; bin < SL_HW_NBINS; bin++) {
        int64_t s = 0;
        for (int o = 0; o < SL_RX_NOUTCOMES; o++)
            s += r1.out[bin][o];
        assert_int_equal(s, r1.n[bin]);
    }
}

static void test_bad_config(void **state)
{
    (void)state;
    sl_hw_cfg_t c;
    const char *why = NULL;
    static sl_hw_result_t r;
    small_cfg(&c, 1);
    c.subchannels = 3;
    assert_int_equal(sl_hw_cfg_check(&c, &why), CP_ERR_RANGE);
    assert_non_null(why);
    assert_int_equal(sl_hw_run(&c, &st, &r), CP_ERR_RANGE);
    small_cfg(&c, 1);
    c.rate_hz = 15;
    assert_int_equal(sl_hw_cfg_check(&c, &why), CP_ERR_RANGE);
    small_cfg(&c, 1);
    c.density = 1.0;
    c.road_m = 10000;   /* 10000 vehicles > capacity */
    assert_int_equal(sl_hw_cfg_check(&c, &why), CP_ERR_RANGE);
    small_cfg(&c, 1);
    c.duration_s = NAN;
    assert_int_equal(sl_hw_cfg_check(&c, &why), CP_ERR_RANGE);
    small_cfg(&c, 1);
    c.threads = 3;
    assert_int_equal(sl_hw_cfg_check(&c, &why), CP_ERR_RANGE);
    small_cfg(&c, 1);
    c.harq = 2;
    assert_int_equal(sl_hw_cfg_check(&c, &why), CP_ERR_RANGE);
    small_cfg(&c, 1);
    assert_int_equal(sl_hw_cfg_check(&c, &why), 0);
    assert_null(why);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_bandwidth_20mhz),
        cmocka_unit_test(test_two_threads_same_result),
        cmocka_unit_test(test_harq),
        cmocka_unit_test(test_bad_config),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
