/* Ray casting to the ground plane and pinhole projection. */
#include "camera.h"

#include <cmath>

#include <Eigen/Dense>

namespace cpd {

bool camera_valid(const Camera &c)
{
    if (c.width <= 0 || c.height <= 0 || !(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.cx) ||
        !std::isfinite(c.cy) || !c.position.allFinite() || !c.R.allFinite())
        return false;
    const Eigen::Matrix3d I = c.R * c.R.transpose();
    return (I - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-3 &&
           std::abs(c.R.determinant() - 1.0) < 1e-3;
}

bool pixel_to_ground(const Camera &c, double u, double v, Eigen::Vector3d &world)
{
    const Eigen::Vector3d d_cam((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
    const Eigen::Vector3d d = c.R * d_cam;
    if (d.z() >= -1e-9 || c.position.z() <= 0.0)
        return false;
    const double t = -c.position.z() / d.z();
    world = c.position + t * d;
    return std::isfinite(world.x()) && std::isfinite(world.y());
}

bool world_to_pixel(const Camera &c, const Eigen::Vector3d &world, double &u, double &v)
{
    const Eigen::Vector3d p = c.R.transpose() * (world - c.position);
    if (p.z() <= 1e-6)
        return false;
    u = c.fx * p.x() / p.z() + c.cx;
    v = c.fy * p.y() / p.z() + c.cy;
    return true;
}

Camera make_camera(int width, int height, double hfov_rad, double x, double y, double z,
                   double yaw, double pitch_down)
{
    Camera c;
    c.width = width;
    c.height = height;
    c.fx = c.fy = width / (2.0 * std::tan(hfov_rad / 2.0));
    c.cx = width / 2.0;
    c.cy = height / 2.0;
    c.position = Eigen::Vector3d(x, y, z);
    /* Camera axes in world coordinates at yaw 0, no pitch: x_cam (right) =
     * -y_world, y_cam (down) = -z_world, z_cam (forward) = +x_world. */
    Eigen::Matrix3d base;
    base << 0, 0, 1,
           -1, 0, 0,
            0, -1, 0;
    const Eigen::Matrix3d yawm = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    /* Pitch down: rotate about the camera's x axis (right), forward towards -z. */
    const Eigen::Matrix3d pitch = Eigen::AngleAxisd(-pitch_down, Eigen::Vector3d::UnitX()).toRotationMatrix();
    c.R = yawm * base * pitch;
    return c;
}

} // namespace cpd
