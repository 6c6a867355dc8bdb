/* Short validation run: the SPS highway against the analytical model for
 * the spec's main configuration (docs/sidelink.md: 0.1 veh/m,
 * 10 Hz, 20 dBm, S = 4, 190 B). The PDR MAD of eq. (35) over 0-500 m must
 * be at most 3 percentage points, and each error type must have the
 * published shape: HD flat near lambda/1000, SEN zero to 250 m then rising
 * past one half at 500 m, PRO small and largest beyond 300 m, COL rising
 * from near zero at 0 m to a maximum between 300 and 450 m and falling
 * after it. The full-length report is tools/experiments/sidelink.sh. */
#include "sl_test.h"

#include "highway_sim.h"
#include "sl_analytical.h"

static sl_hw_state_t st;

static void test_main_config(void **state)
{
    (void)state;
    sl_hw_cfg_t c;
    sl_hw_cfg_default(&c);
    c.duration_s = 8.0;
    c.warmup_s = 3.0;
    c.seed = 2026;
    print_message("seed %llu, %.0f s after %.0f s, %.0f m, %d lanes\n",
                  (unsigned long long)c.seed, c.duration_s, c.warmup_s, c.road_m, c.lanes);
    static sl_hw_result_t res;
    assert_int_equal(sl_hw_run(&c, &st, &res), 0);

    sl_analytical_cfg_t ac;
    sl_analytical_cfg_default(&ac);
    double d[SL_HW_NBINS];
    sl_analytical_point_t ana[SL_HW_NBINS];
    for (int b = 0; b < SL_HW_NBINS; b++)
        d[b] = b * SL_HW_BIN_M;
    assert_int_equal(sl_analytical_eval_many(&ac, d, SL_HW_NBINS, ana), 0);

    double pdr[SL_HW_NBINS], hd[SL_HW_NBINS], sen[SL_HW_NBINS], pro[SL_HW_NBINS], col[SL_HW_NBINS];
    double mad = 0.0;
    for (int b = 0; b < SL_HW_NBINS; b++) {
        sl_hw_bin_ratios(&res, b, &pdr[b], &hd[b], &sen[b], &pro[b], &col[b]);
        assert_true(res.n[b] > 2000);
        mad += fabs(pdr[b] - ana[b].pdr) * 100.0;
        print_message("%3.0f m  sim %.4f (hd %.4f sen %.4f pro %.4f col %.4f)  ana %.4f\n", d[b],
                      pdr[b], hd[b], sen[b], pro[b], col[b], ana[b].pdr);
    }
    mad /= SL_HW_NBINS;
    print_message("MAD %.3f %%, CBR sim %.4f ana %.4f\n", mad, res.cbr, ana[0].cbr);
    assert_true(mad <= 3.0);

    int peak = 0;
    for (int b = 0; b < SL_HW_NBINS; b++) {
        assert_near(hd[b], 0.01, 0.005);
        assert_true(pro[b] < 0.01);
        if (d[b] <= 250.0)
            assert_true(sen[b] < 0.002);
        if (b > 0 && d[b] >= 275.0)
            assert_true(sen[b] > sen[b - 1]);
        if (col[b] > col[peak])
            peak = b;
    }
    assert_true(sen[SL_HW_NBINS - 1] > 0.5);
    assert_true(pro[16] > pro[4]);            /* 400 m vs 100 m */
    assert_true(col[0] < 0.005);
    assert_true(d[peak] >= 300.0 && d[peak] <= 450.0);
    assert_true(col[SL_HW_NBINS - 1] < col[peak]);
    assert_true(col[8] < col[peak]);          /* 200 m: still rising */
    assert_near(res.cbr, ana[0].cbr, 0.06);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_main_config)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
