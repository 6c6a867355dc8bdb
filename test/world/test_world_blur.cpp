/* Blur kernel length against the paper's formula: a one-
 * pixel bright column at known depth is smeared over exactly the number of
 * pixels b = v T f / (z Q) says (at lengths the renderer applies exactly). */
#include "effects.h"

#include <cmath>

#include "world_test_util.h"

/* Width of the smear of a single bright column in row 0. */
static int smear_width(double v, double T, double fx, double z)
{
    cv::Mat img(8, 200, CV_32FC3, cv::Scalar(0, 0, 0));
    img.col(100).setTo(cv::Scalar(255, 255, 255));
    cv::Mat zb(8, 200, CV_32F, cv::Scalar(z)), scratch;
    cpw::apply_motion_blur(img, zb, v, T, fx, scratch);
    int n = 0;
    for (int x = 0; x < 200; ++x)
        n += img.at<cv::Vec3f>(0, x)[0] > 1e-3f;
    return n;
}

static void test_formula(void **state)
{
    (void)state;
    /* f = 1.66 mm, Q = 3 um (f/Q = 554 px), 20 m/s, 10 ms, 10 m: 11.07 px */
    double b = cpw::blur_length_px(20, 0.01, 1.6628e-3, 3e-6, 10);
    assert_true(std::fabs(b - 11.0853) < 1e-3);
    /* linear in speed, inverse in depth */
    assert_true(std::fabs(cpw::blur_length_px(40, 0.01, 1.6628e-3, 3e-6, 10) - 2 * b) < 1e-9);
    assert_true(std::fabs(cpw::blur_length_px(20, 0.01, 1.6628e-3, 3e-6, 20) - b / 2) < 1e-9);
    /* the general form reduces to it at phi = 0 */
    assert_true(std::fabs(cpw::blur_length_general(20, 0.01, 1.6628e-3, 3e-6, 55, 0, 10) - b) < 1e-9);
    /* at phi = 90 degrees (motion along the optical axis) it is the radial
     * smear S v T / (v T + z) */
    double radial = cpw::blur_length_general(20, 0.01, 1.6628e-3, 3e-6, 55, M_PI / 2, 10);
    assert_true(std::fabs(std::fabs(radial) - 55 * 0.2 / 10.2) < 1e-9);
}

static void test_kernel_length_matches_formula(void **state)
{
    (void)state;
    /* fx = 500 px, v T = 0.2 m: b = 100 / z */
    const double cases[][2] = {{10, 10}, {5, 20}, {25, 4}, {50, 2}, {3.125, 32}};
    for (const auto &c : cases) {
        double z = c[0];
        double b = cpw::blur_length_px(20, 0.01, 500 * 3e-6, 3e-6, z);
        assert_true(std::fabs(b - c[1]) < 1e-9);
        int w = smear_width(20, 0.01, 500, z);
        print_message("z %.3f m: formula %.3f px, smear %d px\n", z, b, w);
        assert_int_equal(w, (int)c[1]);
    }
    /* in between, the nearest applied length: 100 / 9 = 11.1 -> 12 */
    assert_int_equal(cpw::blur_quantise(100 / 9.0), 12);
    assert_int_equal(smear_width(20, 0.01, 500, 9), 12);
}

static void test_no_blur_when_stopped_or_sky(void **state)
{
    (void)state;
    assert_int_equal(smear_width(0, 0.01, 500, 10), 1);
    assert_int_equal(smear_width(20, 0.0, 500, 10), 1);
    assert_int_equal(smear_width(20, 0.01, 500, INFINITY), 1);
    /* very near: capped at the longest kernel */
    assert_int_equal(smear_width(30, 0.02, 500, 0.5), cpw::kMaxBlurPx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_formula),
        cmocka_unit_test(test_kernel_length_matches_formula),
        cmocka_unit_test(test_no_blur_when_stopped_or_sky),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
