/* Band placement from the camera's horizon (band_place.h). */
#include "band_place.h"

#include <algorithm>
#include <cmath>

namespace cpd {

bool horizon_row(const Camera &c, double &row)
{
    const Eigen::Vector3d fwd = c.R.col(2);
    Eigen::Vector2d f(fwd.x(), fwd.y());
    if (f.norm() < 1e-6)
        return false;   /* looking straight up or down */
    f.normalize();
    const Eigen::Vector3d far = c.position + 1.0e4 * Eigen::Vector3d(f.x(), f.y(), 0.0);
    double u, v;
    if (!world_to_pixel(c, far, u, v) || !std::isfinite(v))
        return false;
    row = v;
    return true;
}

int band_top_row(const Camera &c, int frame_h, int band_h, double ped_height_m)
{
    const int span = std::max(0, frame_h - band_h);
    double hz;
    if (!horizon_row(c, hz))
        return span / 2;
    const double cam_h = c.position.z();
    double above = ped_height_m > 0 ? (ped_height_m - cam_h) / ped_height_m : 0.2;
    above = std::clamp(above, 0.05, 0.5) + 0.03;
    const long top = std::lround(hz - above * band_h);
    return static_cast<int>(std::clamp<long>(top, 0, span));
}

} // namespace cpd
