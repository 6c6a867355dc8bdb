/* Image-formation effects applied to a rendered radiance image (CV_32FC3,
 * 0..255) with its z-depth buffer (CV_32F, metres along the optical axis;
 * +inf for the sky): fog (fog.cpp), motion blur (blur.cpp), night (night.cpp). */
#ifndef CPW_EFFECTS_H
#define CPW_EFFECTS_H

#include "vehicle_camera.h"

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>

namespace cpw {

/* Koschmieder: transmission over range d (m) at visibility V (m). */
double fog_transmission(double range_m, double visibility_m);

/* I = I t + A (1 - t) per pixel, with the range along each pixel's ray
 * (range = z * ray_norm, ray_norm from ray_norm_map). visibility 0 = clear. */
void apply_fog(cv::Mat &img, const cv::Mat &zbuf, const cv::Mat &ray_norm, double visibility_m,
               const std::array<double, 3> &airlight_bgr);

/* |(u - cx)/fx, (v - cy)/fy, 1| per pixel (CV_32F): range / z-depth. */
cv::Mat ray_norm_map(const CameraModel &cam);

/* Motion-blur length in pixels, the paper's eq. for f2 (after Xiao 2021 and
 * Cortes-Gallardo 2018): b = v T [f cos(phi) - Q S sin(phi)] / (v T Q sin(phi) + z Q),
 * with v speed (m/s), T exposure (s), f focal length (m), Q pixel pitch (m),
 * S the object's start position in the image (px from the centre), phi the
 * angle between motion and image plane, z the perpendicular distance (m). */
double blur_length_general(double v, double T, double f_m, double Q_m, double S_px, double phi_rad, double z_m);
/* phi = 0 (motion parallel to the image plane, the paper's worst case):
 * b = v T f / (z Q), linear in speed. */
double blur_length_px(double v, double T, double f_m, double Q_m, double z_m);

/* The kernel lengths the renderer can apply (px); a pixel takes the nearest. */
int blur_quantise(double length_px);
constexpr int kMaxBlurPx = 64;

/* Horizontal box blur whose length at each pixel is blur_length_px at that
 * pixel's depth (the camera's own speed v, exposure T, focal f = fx * Q).
 * scratch is caller-owned and reused between frames. */
void apply_motion_blur(cv::Mat &img, const cv::Mat &zbuf, double v, double T, double fx_px, cv::Mat &scratch);

struct NightParams {
    double ambient;          /* scene light vs day */
    double headlight_range_m;
    double gain;             /* camera gain that lifts the dark frame */
};
/* Night lighting: radiance * (ambient + own headlights' beam), then gain. */
void apply_night(cv::Mat &img, const cv::Mat &zbuf, const cv::Mat &ray_norm, const CameraModel &cam,
                 const NightParams &p);

/* Gaussian sensor noise of sigma (0..255 units) from an explicit seed. */
void add_sensor_noise(cv::Mat &img, double sigma, uint64_t seed, cv::Mat &scratch);

} // namespace cpw

#endif
