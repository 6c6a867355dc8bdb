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

/* Tolerances against the published heavy-load points (points of PDR MAD). */
#define SL_VALIDATION_TOL_S2  6.0
#define SL_VALIDATION_TOL_L20 6.0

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

/* The published simulation of Gonzalez-Martin et al. (Veins; the model's own
 * validation), PDR at 0, 100, 200, 300, 350, 400, 450, 500 m; NaN where the
 * paper gives no point (docs/sidelink.md, "Validation"). */
static const double pub_d[8] = {0, 100, 200, 300, 350, 400, 450, 500};

/* MAD (points) of the highway's PDR against published points. */
static double mad_published(const sl_hw_cfg_t *c, const double pub[8])
{
    static sl_hw_result_t res;
    assert_int_equal(sl_hw_run(c, &st, &res), 0);
    double mad = 0.0;
    int n = 0;
    for (int i = 0; i < 8; i++) {
        double pdr, x;
        sl_hw_bin_ratios(&res, (int)(pub_d[i] / SL_HW_BIN_M), &pdr, &x, &x, &x, &x);
        print_message("%3.0f m  sim %.4f  published %.4f\n", pub_d[i], pdr, pub[i]);
        if (isnan(pub[i]))
            continue;
        assert_true(res.n[(int)(pub_d[i] / SL_HW_BIN_M)] > 2000);
        mad += fabs(pdr - pub[i]) * 100.0;
        n++;
    }
    print_message("MAD against the published simulation %.2f points (%d distances), CBR %.3f\n",
                  mad / n, n, res.cbr);
    return mad / n;
}

/* The heavy loads (CBR about 0.86): 0.3 veh/m, 10 Hz, 20 dBm, S = 2, and
 * 0.3 veh/m, 20 Hz, S = 4, 3 km ring, 5 s after 2 s. The target for the
 * first is 2 points MAD; what the emulator reaches is stated in
 * channel_emu/README.md, and this test holds it there (a regression of
 * the SPS or of the reception beyond the tolerance fails it). */
static void test_published_heavy_load(void **state)
{
    (void)state;
    static const double s2[8] = {0.9878, 0.8984, 0.7341, 0.4612, 0.3475, 0.2436, 0.1475, 0.0866};
    static const double l20[8] = {NAN, NAN, 0.6395, 0.3535, NAN, NAN, NAN, NAN};
    sl_hw_cfg_t c;
    sl_hw_cfg_default(&c);
    c.density = 0.3;
    c.subchannels = 2;
    c.road_m = 3000.0;
    c.duration_s = 5.0;
    c.warmup_s = 2.0;
    c.seed = 17;
    c.threads = 2;
    print_message("seed %llu: 0.3 veh/m, 10 Hz, 20 dBm, S = 2\n", (unsigned long long)c.seed);
    assert_true(mad_published(&c, s2) <= SL_VALIDATION_TOL_S2);
    c.subchannels = 4;
    c.rate_hz = 20.0;
    print_message("seed %llu: 0.3 veh/m, 20 Hz, 20 dBm, S = 4\n", (unsigned long long)c.seed);
    assert_true(mad_published(&c, l20) <= SL_VALIDATION_TOL_L20);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_main_config),
                                       cmocka_unit_test(test_published_heavy_load)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
