/* Pinhole camera geometry of the simulator. The rotation's columns are the
 * camera axes in world coordinates: x = right, y = down, z = forward, so
 * R * p_cam + position = p_world. */
#include "vehicle_camera.h"

#include <cmath>

namespace cpw {

double focal_px(int width, double hfov_deg)
{
    return (width / 2.0) / std::tan(hfov_deg * M_PI / 360.0);
}

CameraModel make_camera(const CameraSpec &s, const Pose2 &veh)
{
    CameraModel c;
    c.width = s.width;
    c.height = s.height;
    c.fx = c.fy = focal_px(s.width, s.hfov_deg);
    c.cx = (s.width - 1) / 2.0;
    c.cy = (s.height - 1) / 2.0;
    const double ch = std::cos(veh.heading), sh = std::sin(veh.heading);
    c.position = {veh.x + ch * s.mount_x_m - sh * s.mount_y_m, veh.y + sh * s.mount_x_m + ch * s.mount_y_m,
                s.mount_z_m};
    const double yaw = veh.heading + s.yaw_deg * M_PI / 180.0, pitch = s.pitch_deg * M_PI / 180.0;
    Eigen::Vector3d fwd(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch));
    Eigen::Vector3d right(std::sin(yaw), -std::cos(yaw), 0);
    Eigen::Vector3d down = fwd.cross(right);
    c.R.col(0) = right;
    c.R.col(1) = down;
    c.R.col(2) = fwd;
    c.exposure_s = s.exposure_s;
    c.pixel_m = s.pixel_m;
    return c;
}

Eigen::Vector3d to_camera(const CameraModel &cam, const Eigen::Vector3d &w)
{
    return cam.R.transpose() * (w - cam.position);
}

bool project(const CameraModel &cam, const Eigen::Vector3d &w, double *u, double *v, double *z)
{
    Eigen::Vector3d p = to_camera(cam, w);
    *z = p.z();
    if (p.z() <= 1e-6)
        return false;
    *u = cam.fx * p.x() / p.z() + cam.cx;
    *v = cam.fy * p.y() / p.z() + cam.cy;
    return true;
}

} // namespace cpw
