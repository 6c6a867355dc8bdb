/* Night as reduced light and noise: far scene points get the
 * ambient light times the gain, the road just ahead gets the low beams; the
 * sensor noise has the asked sigma and is reproducible from its seed. */
#include "effects.h"

#include <cmath>

#include "world_test_util.h"

static void test_ambient_and_beams(void **state)
{
    (void)state;
    cpw::CameraSpec s;
    s.width = 160;
    s.height = 120;
    cpw::CameraModel cam = cpw::make_camera(s, cpw::Pose2{0, 0, 0});
    cv::Mat norm = cpw::ray_norm_map(cam);
    cv::Mat img(120, 160, CV_32FC3, cv::Scalar(100, 100, 100));
    cv::Mat z(120, 160, CV_32F, cv::Scalar(500)); /* far away */
    z.row(110).setTo(cv::Scalar(6));                /* road 6 m ahead, low in the image */
    cpw::NightParams p{0.12, 35, 2.0};
    cpw::apply_night(img, z, norm, cam, p);
    /* far: ambient * gain = 0.24 of the day radiance */
    assert_true(std::fabs(img.at<cv::Vec3f>(10, 80)[0] - 24.0f) < 0.01f);
    /* near road straight ahead: ambient + 0.9 * beam(range, angle), times gain */
    double range = 6.0 * norm.at<float>(110, 80); /* along the ray */
    double beam = std::exp(-std::pow(range / 35.0, 2));
    double ang = (80 - cam.cx) / cam.fx;
    double want = 100 * (0.12 + 0.9 * beam * std::exp(-std::pow(ang / 0.45, 2))) * 2.0;
    assert_true(std::fabs(img.at<cv::Vec3f>(110, 80)[0] - want) < 0.05);
    /* beams fall off to the sides */
    assert_true(img.at<cv::Vec3f>(110, 0)[0] < img.at<cv::Vec3f>(110, 80)[0]);
}

static void test_noise(void **state)
{
    (void)state;
    cv::Mat a(200, 200, CV_32FC3, cv::Scalar(50, 50, 50)), b = a.clone(), c = a.clone(), scratch;
    cpw::add_sensor_noise(a, 7.0, 42, scratch);
    cpw::add_sensor_noise(b, 7.0, 42, scratch);
    cpw::add_sensor_noise(c, 7.0, 43, scratch);
    assert_true(cv::norm(a - b) == 0); /* same seed, same noise */
    assert_true(cv::norm(a - c) > 0);
    cv::Scalar mean, sd;
    cv::meanStdDev(a.reshape(1), mean, sd);
    print_message("noise mean %.3f sd %.3f\n", mean[0], sd[0]);
    assert_true(std::fabs(mean[0] - 50) < 0.2 && std::fabs(sd[0] - 7.0) < 0.2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ambient_and_beams),
        cmocka_unit_test(test_noise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
