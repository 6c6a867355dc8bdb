/* Fog transmission at known depths: Koschmieder's
 * t = exp(-3.912 d / V), applied per pixel by range along the ray. */
#include "effects.h"

#include <cmath>

#include "world_test_util.h"

static void test_transmission_values(void **state)
{
    (void)state;
    /* at d = V contrast is 2 % by the definition of visibility */
    assert_true(std::fabs(cpw::fog_transmission(40, 40) - 0.02) < 1e-4);
    assert_true(std::fabs(cpw::fog_transmission(20, 40) - std::exp(-1.956)) < 1e-12);
    assert_true(std::fabs(cpw::fog_transmission(0, 40) - 1) < 1e-12);
    assert_true(cpw::fog_transmission(1e9, 40) < 1e-12);
    assert_true(cpw::fog_transmission(INFINITY, 40) == 0);
    assert_true(cpw::fog_transmission(100, 0) == 1); /* 0 = clear */
}

static void test_apply_per_pixel(void **state)
{
    (void)state;
    cpw::CameraSpec s;
    s.width = 64;
    s.height = 48;
    cpw::CameraModel cam = cpw::make_camera(s, cpw::Pose2{0, 0, 0});
    cv::Mat norm = cpw::ray_norm_map(cam);
    cv::Mat img(48, 64, CV_32FC3, cv::Scalar(20, 40, 60));
    cv::Mat z(48, 64, CV_32F);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x)
            z.at<float>(y, x) = (float)(5.0 * (1 + x % 8)); /* 5 .. 40 m */
    z.at<float>(0, 0) = INFINITY;                           /* sky */
    const std::array<double, 3> A{{200, 210, 220}};
    cv::Mat out = img.clone();
    cpw::apply_fog(out, z, norm, 50, A);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            double range = z.at<float>(y, x) * norm.at<float>(y, x);
            double t = cpw::fog_transmission(range, 50);
            for (int c = 0; c < 3; ++c) {
                double want = img.at<cv::Vec3f>(y, x)[c] * t + A[(size_t)c] * (1 - t);
                assert_true(std::fabs(out.at<cv::Vec3f>(y, x)[c] - want) < 1e-3);
            }
        }
    /* the sky is pure airlight */
    assert_true(std::fabs(out.at<cv::Vec3f>(0, 0)[2] - 220) < 1e-4);
    /* the centre pixel at 40 m of a V = 50 m fog keeps exp(-3.1296) = 4.4 % */
    double t40 = std::exp(-3.912 * 40 * norm.at<float>(24, 31) / 50);
    assert_true(std::fabs(t40 - 0.0437) < 1e-3);
}

static void test_clear_is_identity(void **state)
{
    (void)state;
    cv::Mat img(4, 4, CV_32FC3, cv::Scalar(1, 2, 3)), z(4, 4, CV_32F, cv::Scalar(10)), n(4, 4, CV_32F, cv::Scalar(1));
    cv::Mat out = img.clone();
    cpw::apply_fog(out, z, n, 0, {{9, 9, 9}});
    assert_true(cv::norm(out - img) == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_transmission_values),
        cmocka_unit_test(test_apply_per_pixel),
        cmocka_unit_test(test_clear_is_identity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
