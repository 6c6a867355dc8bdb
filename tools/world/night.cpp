/* Night (night as reduced light and noise): the scene's
 * radiance is scaled by the ambient light plus the camera vehicle's own low
 * beams (a forward cone whose light falls with range), then lifted by the
 * camera's gain; the sensor noise added later is larger at night (the gain
 * amplifies it), see add_sensor_noise. */
#include "effects.h"

#include <opencv2/core.hpp>

#include <cmath>

namespace cpw {

void apply_night(cv::Mat &img, const cv::Mat &zbuf, const cv::Mat &ray_norm, const CameraModel &cam,
                 const NightParams &p)
{
    const double R = p.headlight_range_m > 0 ? p.headlight_range_m : 1.0;
    for (int y = 0; y < img.rows; ++y) {
        cv::Vec3f *px = img.ptr<cv::Vec3f>(y);
        const float *z = zbuf.ptr<float>(y);
        const float *n = ray_norm.ptr<float>(y);
        /* low beams light the road, not much above ~1.5 m over the horizon */
        double above = (cam.cy - y) / cam.fy;
        for (int x = 0; x < img.cols; ++x) {
            double beam = 0;
            if (p.headlight_range_m > 0 && std::isfinite(z[x])) {
                double range = z[x] * n[x];
                double ang = (x - cam.cx) / cam.fx;
                double lift = above > 0 ? std::exp(-std::pow(above * range / 1.2, 2)) : 1.0;
                beam = std::exp(-std::pow(range / R, 2)) * std::exp(-std::pow(ang / 0.45, 2)) * lift;
            }
            float g = (float)((p.ambient + 0.9 * beam) * p.gain);
            px[x] *= g;
        }
    }
}

void add_sensor_noise(cv::Mat &img, double sigma, uint64_t seed, cv::Mat &scratch)
{
    if (sigma <= 0)
        return;
    cv::RNG rng(seed ? seed : 1); /* explicit state: the caller derives the seed */
    scratch.create(img.size(), CV_32FC3);
    rng.fill(scratch, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma));
    img += scratch;
}

} // namespace cpw
