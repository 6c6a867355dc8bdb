/* The project's one pinhole camera type, used by the detector (ground-plane
 * fusion) and the scene simulator (tools/world renders with it), with one
 * pair of converters to and from cp_camera_model_t (camera_lcm.h).
 * Conventions as lcmtypes/cp_camera_model_t.lcm: world x along the road,
 * y left, z up; camera frame x right, y down, z forward (OpenCV); R is
 * camera-to-world, position the camera centre in the world; the ground is
 * the plane z = 0. */
#ifndef CP_DETECT_CAMERA_H
#define CP_DETECT_CAMERA_H

#include <Eigen/Core>

namespace cpd {

struct Camera {
    int width = 0, height = 0;
    double fx = 0, fy = 0, cx = 0, cy = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();   /* camera -> world */
    double exposure_s = 0;   /* exposure time (s), for the motion-blur term */
    double pixel_m = 0;      /* pixel pitch on the sensor (m) */
};

/* Checks intrinsics (positive size and focal lengths) and that R is a
 * rotation (orthonormal, det +1, within 1e-3). */
bool camera_valid(const Camera &c);

/* Intersects the ray through pixel (u, v) with z = 0. False when the ray
 * does not go down to the ground in front of the camera. */
bool pixel_to_ground(const Camera &c, double u, double v, Eigen::Vector3d &world);

/* Projects a world point; false when it is behind the camera. */
bool world_to_pixel(const Camera &c, const Eigen::Vector3d &world, double &u, double &v);

/* A camera looking along heading yaw (rad, from world +x towards +y), with
 * pitch down (rad), at (x, y, height): a convenience for tests, tools and
 * simulators that build camera models. */
Camera make_camera(int width, int height, double hfov_rad, double x, double y, double z,
                   double yaw, double pitch_down);

} // namespace cpd

#endif
