/* Projection of known points through make_camera/project,
 * and the camera_model_t round trip. */
#include "vehicle_camera.h"
#include "cp_camera_model_t.h"

#include <cmath>

#include "world_test_util.h"

static cpw::CameraSpec spec640()
{
    cpw::CameraSpec s;
    s.width = 640;
    s.height = 480;
    s.hfov_deg = 60;
    s.mount_x_m = 0;
    s.mount_y_m = 0;
    s.mount_z_m = 1.5;
    return s;
}

static void test_focal_length(void **state)
{
    (void)state;
    /* 640 px over 60 degrees: f = 320 / tan(30 deg) = 554.256 px */
    assert_true(std::fabs(cpw::focal_px(640, 60) - 554.2562584) < 1e-6);
}

static void test_known_points_heading0(void **state)
{
    (void)state;
    cpw::CameraModel c = cpw::make_camera(spec640(), cpw::Pose2{0, 0, 0});
    double u, v, z;
    /* straight ahead at camera height: the principal point */
    assert_true(cpw::project(c, Eigen::Vector3d(10, 0, 1.5), &u, &v, &z));
    assert_true(std::fabs(u - 319.5) < 1e-9 && std::fabs(v - 239.5) < 1e-9 && std::fabs(z - 10) < 1e-9);
    /* 1 m to the left (world +y) appears left of centre by f / 10 */
    assert_true(cpw::project(c, Eigen::Vector3d(10, 1, 1.5), &u, &v, &z));
    assert_true(std::fabs(u - (319.5 - c.fx / 10)) < 1e-9);
    /* a ground point 20 m ahead lies f * 1.5 / 20 below centre */
    assert_true(cpw::project(c, Eigen::Vector3d(20, 0, 0), &u, &v, &z));
    assert_true(std::fabs(v - (239.5 + c.fy * 1.5 / 20)) < 1e-9);
    /* a 1.7 m pedestrian at 20 m is f * 1.7 / 20 = 47.1 px tall */
    double u2, v2, z2;
    assert_true(cpw::project(c, Eigen::Vector3d(20, 0, 1.7), &u2, &v2, &z2));
    assert_true(std::fabs((v - v2) - 47.1117820) < 1e-6);
    /* behind the camera: not projected */
    assert_false(cpw::project(c, Eigen::Vector3d(-5, 0, 1.5), &u, &v, &z));
}

static void test_heading_and_mount(void **state)
{
    (void)state;
    cpw::CameraSpec s = spec640();
    s.mount_x_m = 2.0;
    /* vehicle at (100, 5) facing +y (90 degrees): the camera sits 2 m ahead */
    cpw::CameraModel c = cpw::make_camera(s, cpw::Pose2{100, 5, M_PI / 2});
    assert_true((c.position - Eigen::Vector3d(100, 7, 1.5)).norm() < 1e-9);
    double u, v, z;
    assert_true(cpw::project(c, Eigen::Vector3d(100, 17, 1.5), &u, &v, &z));
    assert_true(std::fabs(u - 319.5) < 1e-9 && std::fabs(z - 10) < 1e-9);
    /* facing +y, world -x is on the left and +x on the right */
    assert_true(cpw::project(c, Eigen::Vector3d(99, 17, 1.5), &u, &v, &z));
    assert_true(std::fabs(u - (319.5 - c.fx / 10)) < 1e-9);
    assert_true(cpw::project(c, Eigen::Vector3d(101, 17, 1.5), &u, &v, &z));
    assert_true(u > 319.5);
    /* rotation is orthonormal and right-handed */
    assert_true((c.R * c.R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    assert_true(std::fabs(c.R.determinant() - 1) < 1e-12);
}

static void test_pitch_down(void **state)
{
    (void)state;
    cpw::CameraSpec s = spec640();
    s.pitch_deg = 10;
    cpw::CameraModel c = cpw::make_camera(s, cpw::Pose2{0, 0, 0});
    double u, v, z;
    /* the optical axis hits the ground at 1.5 / tan(10 deg) */
    assert_true(cpw::project(c, Eigen::Vector3d(1.5 / std::tan(10 * M_PI / 180), 0, 0), &u, &v, &z));
    assert_true(std::fabs(u - 319.5) < 1e-9 && std::fabs(v - 239.5) < 1e-9);
}

static void test_camera_model_roundtrip(void **state)
{
    (void)state;
    cpw::CameraModel c = cpw::make_camera(spec640(), cpw::Pose2{3, -1.75, 0.3});
    cp_camera_model_t m{};
    cpd::camera_to_msg(c, m);
    assert_int_equal(m.width, 640);
    /* row-major camera-to-world: element (0,2) is the forward axis' x */
    assert_true(std::fabs(m.rotation[2] - std::cos(0.3)) < 1e-12);
    cpw::CameraModel b = cpd::camera_from_msg(m);
    assert_true((b.R - c.R).norm() == 0 && (b.position - c.position).norm() == 0);
    assert_true(b.fx == c.fx && b.cy == c.cy && b.exposure_s == c.exposure_s && b.pixel_m == c.pixel_m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_focal_length),      cmocka_unit_test(test_known_points_heading0),
        cmocka_unit_test(test_heading_and_mount), cmocka_unit_test(test_pitch_down),
        cmocka_unit_test(test_camera_model_roundtrip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
