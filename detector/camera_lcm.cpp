/* Camera <-> cp_camera_model_t. */
#include "camera_lcm.h"

#include <cstring>

namespace cpd {

Camera camera_from_msg(const cp_camera_model_t &m)
{
    Camera c;
    c.width = m.width;
    c.height = m.height;
    c.fx = m.fx;
    c.fy = m.fy;
    c.cx = m.cx;
    c.cy = m.cy;
    c.position = Eigen::Vector3d(m.position[0], m.position[1], m.position[2]);
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            c.R(r, k) = m.rotation[3 * r + k];
    c.exposure_s = m.exposure_s;
    c.pixel_m = m.pixel_m;
    return c;
}

bool camera_fits(const Camera &c, int img_w, int img_h)
{
    return camera_valid(c) && c.width == img_w && c.height == img_h;
}

void camera_to_msg(const Camera &c, cp_camera_model_t &m)
{
    std::memset(&m, 0, sizeof m);
    m.width = c.width;
    m.height = c.height;
    m.fx = c.fx;
    m.fy = c.fy;
    m.cx = c.cx;
    m.cy = c.cy;
    for (int i = 0; i < 3; ++i)
        m.position[i] = c.position[i];
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            m.rotation[3 * r + k] = c.R(r, k);
    m.exposure_s = c.exposure_s;
    m.pixel_m = c.pixel_m;
}

} // namespace cpd
