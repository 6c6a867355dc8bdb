/* The analytical model against the published numbers of docs/sidelink.md
 * section 3 (main configuration: 0.1 veh/m, 10 Hz, 20 dBm, S = 4, 190 B),
 * plus the table API the ego's link estimator uses. The tolerances say how
 * far this implementation may sit from [A]'s output: PRO is compared
 * looser because [A]'s virtual -180 dBm interferer raises it by up to
 * 3.5e-4 (section 2.2, "Numerical artefact"). */
#include "sl_test.h"

#include "cp_err.h"
#include "sl_analytical.h"

static const double dist[8] = {0, 100, 200, 300, 350, 400, 450, 500};
static const double pdr_pub[8] = {0.9898, 0.9766, 0.9545, 0.8875, 0.8234, 0.6918, 0.4943, 0.2938};
static const double sen_pub[8] = {0.0000, 0.0000, 0.0000, 0.0043, 0.0415, 0.1679, 0.3883, 0.6254};
static const double pro_pub[8] = {0.0001, 0.0001, 0.0001, 0.0013, 0.0033, 0.0053, 0.0056, 0.0043};
static const double col_pub[8] = {0.0001, 0.0133, 0.0354, 0.0969, 0.1218, 0.1249, 0.1019, 0.0666};

static void test_main_config_published(void **state)
{
    (void)state;
    sl_analytical_cfg_t c;
    sl_analytical_cfg_default(&c);
    for (int i = 0; i < 8; i++) {
        sl_analytical_point_t p;
        assert_int_equal(sl_analytical_eval(&c, dist[i], &p), 0);
        print_message("d=%3.0f pdr=%.4f hd=%.4f sen=%.4f pro=%.5f col=%.4f cbr=%.4f\n", dist[i],
                      p.pdr, p.p_hd, p.p_sen, p.p_pro, p.p_col, p.cbr);
        assert_near(p.pdr, pdr_pub[i], 6e-4);
        assert_near(p.p_hd, 0.0100, 1e-12);
        assert_near(p.p_sen, sen_pub[i], 1e-4);
        assert_near(p.p_pro, pro_pub[i], 4e-4);
        assert_near(p.p_col, col_pub[i], 2e-4);
        assert_near(p.cbr, 0.229, 5e-4);
        assert_near(p.pdr + p.p_hd + p.p_sen + p.p_pro + p.p_col, 1.0, 1e-12);
    }
}

static void test_other_configs_shape(void **state)
{
    (void)state;
    /* Higher density: more collisions and a busier channel; higher power:
     * fewer SEN losses at 450 m. */
    sl_analytical_cfg_t c;
    sl_analytical_point_t a, b;
    sl_analytical_cfg_default(&c);
    assert_int_equal(sl_analytical_eval(&c, 300, &a), 0);
    c.density_veh_per_m = 0.3;
    assert_int_equal(sl_analytical_eval(&c, 300, &b), 0);
    assert_true(b.p_col > a.p_col);
    assert_true(b.cbr > a.cbr);
    sl_analytical_cfg_default(&c);
    c.tx_power_dbm = 23;
    assert_int_equal(sl_analytical_eval(&c, 450, &b), 0);
    sl_analytical_cfg_default(&c);
    assert_int_equal(sl_analytical_eval(&c, 450, &a), 0);
    assert_true(b.p_sen < a.p_sen);
    sl_analytical_cfg_default(&c);
    c.subchannels = 2;
    c.rate_hz = 20;
    assert_int_equal(sl_analytical_eval(&c, 100, &b), 0);
    assert_near(b.p_hd, 0.02, 1e-12);
}

static void test_bad_input(void **state)
{
    (void)state;
    sl_analytical_cfg_t c;
    sl_analytical_point_t p;
    sl_analytical_cfg_default(&c);
    assert_int_equal(sl_analytical_eval(NULL, 10, &p), CP_ERR_ARG);
    assert_int_equal(sl_analytical_eval(&c, 10, NULL), CP_ERR_ARG);
    assert_int_equal(sl_analytical_eval(&c, -1, &p), CP_ERR_RANGE);
    assert_int_equal(sl_analytical_eval(&c, NAN, &p), CP_ERR_RANGE);
    c.subchannels = 3;
    assert_int_equal(sl_analytical_eval(&c, 10, &p), CP_ERR_RANGE);
    sl_analytical_cfg_default(&c);
    c.packet_bytes = 191;
    assert_int_equal(sl_analytical_cfg_check(&c), CP_ERR_RANGE);
    sl_analytical_cfg_default(&c);
    c.density_veh_per_m = 0;
    assert_int_equal(sl_analytical_cfg_check(&c), CP_ERR_RANGE);
    sl_analytical_cfg_default(&c);
    c.spsr_factor = NAN;
    assert_int_equal(sl_analytical_cfg_check(&c), CP_ERR_RANGE);
}

static void test_table(void **state)
{
    (void)state;
    static sl_analytical_table_t t;   /* caller-owned, as the ego holds it */
    sl_analytical_cfg_t c;
    sl_analytical_cfg_default(&c);
    assert_int_equal(sl_analytical_table_init(&t, &c), 0);
    assert_int_equal(t.valid, 1);
    for (int i = 0; i < 8; i++)
        assert_near(sl_analytical_table_per(&t, dist[i]), 1.0 - pdr_pub[i], 6e-4);
    /* between points: linear between the two neighbours */
    double lo = sl_analytical_table_per(&t, 400), hi = sl_analytical_table_per(&t, 405);
    assert_near(sl_analytical_table_per(&t, 401.25), lo + 0.25 * (hi - lo), 1e-12);
    /* a direct evaluation lies close to the interpolation */
    sl_analytical_point_t p;
    assert_int_equal(sl_analytical_eval(&c, 402.5, &p), 0);
    assert_near(sl_analytical_table_per(&t, 402.5), 1.0 - p.pdr, 2e-3);
    /* clamping */
    assert_near(sl_analytical_table_per(&t, -5), sl_analytical_table_per(&t, 0), 0);
    assert_near(sl_analytical_table_per(&t, 5000), sl_analytical_table_per(&t, SL_TABLE_MAX_M), 0);
    assert_true(sl_analytical_table_per(&t, SL_TABLE_MAX_M) > 0.99);
    assert_int_equal(sl_analytical_table_point(&t, 250, &p), 0);
    assert_near(p.cbr, 0.229, 5e-4);
    /* batch evaluation equals single calls */
    double d3[3] = {0, 250, 480};
    sl_analytical_point_t m3[3];
    assert_int_equal(sl_analytical_eval_many(&c, d3, 3, m3), 0);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(sl_analytical_eval(&c, d3[i], &p), 0);
        assert_near(m3[i].pdr, p.pdr, 1e-15);
    }
    /* invalid: PER 1, error from point */
    c.subchannels = 5;
    assert_int_equal(sl_analytical_table_init(&t, &c), CP_ERR_RANGE);
    assert_int_equal(t.valid, 0);
    assert_near(sl_analytical_table_per(&t, 100), 1.0, 0);
    assert_int_equal(sl_analytical_table_point(&t, 100, &p), CP_ERR_STATE);
    assert_near(sl_analytical_table_per(NULL, 100), 1.0, 0);
}

static void test_cbr_and_density(void **state)
{
    (void)state;
    sl_analytical_cfg_t c;
    sl_analytical_cfg_default(&c);
    double cbr = 0, beta = 0;
    assert_int_equal(sl_analytical_cbr(&c, &cbr), 0);
    assert_near(cbr, 0.229, 5e-4);   /* docs/sidelink.md section 6 */
    /* the inverse recovers the density of each of the model's grid */
    const double b[3] = {0.1, 0.2, 0.3};
    for (int i = 0; i < 3; i++) {
        c.density_veh_per_m = b[i];
        assert_int_equal(sl_analytical_cbr(&c, &cbr), 0);
        assert_int_equal(sl_analytical_density_for_cbr(&c, cbr, &beta), 0);
        assert_near(beta, b[i], 1e-6);
    }
    /* CBR grows with density */
    double c1, c2;
    c.density_veh_per_m = 0.05;
    assert_int_equal(sl_analytical_cbr(&c, &c1), 0);
    c.density_veh_per_m = 0.15;
    assert_int_equal(sl_analytical_cbr(&c, &c2), 0);
    assert_true(c2 > c1);
    assert_int_equal(sl_analytical_density_for_cbr(&c, 1.5, &beta), CP_ERR_RANGE);
    assert_int_equal(sl_analytical_density_for_cbr(&c, -0.1, &beta), CP_ERR_RANGE);
    assert_int_equal(sl_analytical_density_for_cbr(&c, 0.3, NULL), CP_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_main_config_published),
        cmocka_unit_test(test_other_configs_shape),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_cbr_and_density),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
