/* Fog by Koschmieder's law: the transmission over a path of
 * length d is t = exp(-beta d), and the visibility V is the distance at which
 * contrast falls to 2 %: beta = -ln(0.02) / V = 3.912 / V. A pixel blends its
 * radiance toward the airlight: I = J t + A (1 - t), d being the range along
 * the pixel's ray (not the z-depth), so the image edges fog a bit more. */
#include "effects.h"

#include <cmath>
#include <limits>

namespace cpw {

double fog_transmission(double range_m, double visibility_m)
{
    if (visibility_m <= 0)
        return 1.0;
    if (!std::isfinite(range_m))
        return 0.0;
    return std::exp(-3.912 * range_m / visibility_m);
}

cv::Mat ray_norm_map(const CameraModel &cam)
{
    cv::Mat m(cam.height, cam.width, CV_32F);
    for (int v = 0; v < cam.height; ++v) {
        float *row = m.ptr<float>(v);
        double yn = (v - cam.cy) / cam.fy;
        for (int u = 0; u < cam.width; ++u) {
            double xn = (u - cam.cx) / cam.fx;
            row[u] = (float)std::sqrt(1 + xn * xn + yn * yn);
        }
    }
    return m;
}

void apply_fog(cv::Mat &img, const cv::Mat &zbuf, const cv::Mat &ray_norm, double V,
               const std::array<double, 3> &A)
{
    if (V <= 0)
        return;
    const float k = (float)(-3.912 / V);
    const float a0 = (float)A[0], a1 = (float)A[1], a2 = (float)A[2];
    for (int y = 0; y < img.rows; ++y) {
        cv::Vec3f *p = img.ptr<cv::Vec3f>(y);
        const float *z = zbuf.ptr<float>(y);
        const float *n = ray_norm.ptr<float>(y);
        for (int x = 0; x < img.cols; ++x) {
            float t = std::isfinite(z[x]) ? std::exp(k * z[x] * n[x]) : 0.0f;
            float s = 1.0f - t;
            p[x][0] = p[x][0] * t + a0 * s;
            p[x][1] = p[x][1] * t + a1 * s;
            p[x][2] = p[x][2] * t + a2 * s;
        }
    }
}

} // namespace cpw
