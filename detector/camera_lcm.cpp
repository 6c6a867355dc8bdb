/* Camera <-> cp_camera_model_t. */
#include "camera_lcm.h"

#include <cstring>

namespace cpd {

bool camera_from_msg(const cp_camera_model_t &m, int img_w, int img_h, Camera &c)
{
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
}

} // namespace cpd
