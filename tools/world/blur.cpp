/* Motion blur from the camera's speed with the paper's formula (its eq. for
 * f2, after Xiao et al. 2021 / Cortes-Gallardo et al. 2018):
 *   b = v T [f cos(phi) - Q S sin(phi)] / (v T Q sin(phi) + z Q)   (pixels)
 * The paper uses phi = 0, where b = v T f / (z Q): linear in speed and
 * inversely proportional to depth. The renderer applies that phi = 0 case per
 * pixel, with z from the depth buffer, as a horizontal box kernel (the motion
 * taken parallel to the image plane, as the paper does): near road texture
 * smears, the sky does not. Lengths are quantised to a small set so each
 * length is one separable box filter over the rows that need it. */
#include "effects.h"

#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>

namespace cpw {

namespace {
constexpr std::array<int, 20> kLengths{{1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32, 40, 48, 56, 64}};
}

double blur_length_general(double v, double T, double f, double Q, double S, double phi, double z)
{
    return v * T * (f * std::cos(phi) - Q * S * std::sin(phi)) / (v * T * Q * std::sin(phi) + z * Q);
}

double blur_length_px(double v, double T, double f, double Q, double z)
{
    return v * T * f / (z * Q);
}

int blur_quantise(double len)
{
    if (!(len > 1.0))
        return 1;
    int best = kLengths[0];
    for (int l : kLengths)
        if (std::fabs(l - len) < std::fabs(best - len))
            best = l;
    return best;
}

void apply_motion_blur(cv::Mat &img, const cv::Mat &zbuf, double v, double T, double fx, cv::Mat &scratch)
{
    const double k = v * T * fx; /* b = k / z, since f / Q = fx in pixels */
    if (k <= 0)
        return;
    /* Per row, the span of kernel lengths present (ground depth grows
     * upward, so most lengths occupy a band of rows). */
    const size_t nl = kLengths.size();
    std::array<int, kLengths.size()> r0, r1;
    r0.fill(img.rows);
    r1.fill(-1);
    cv::Mat idx(img.rows, img.cols, CV_8U);
    for (int y = 0; y < img.rows; ++y) {
        const float *z = zbuf.ptr<float>(y);
        uchar *ix = idx.ptr<uchar>(y);
        for (int x = 0; x < img.cols; ++x) {
            double len = std::isfinite(z[x]) && z[x] > 0 ? k / z[x] : 0.0;
            int q = blur_quantise(len > kMaxBlurPx ? kMaxBlurPx : len);
            size_t i = 0;
            while (kLengths[i] != q)
                ++i;
            ix[x] = (uchar)i;
            if (i > 0) {
                r0[i] = std::min(r0[i], y);
                r1[i] = std::max(r1[i], y);
            }
        }
    }
    img.copyTo(scratch);
    for (size_t i = 1; i < nl; ++i) {
        if (r1[i] < r0[i])
            continue;
        cv::Rect band(0, r0[i], img.cols, r1[i] - r0[i] + 1);
        cv::Mat blurred;
        cv::blur(scratch(band), blurred, cv::Size(kLengths[i], 1), cv::Point(-1, -1), cv::BORDER_REPLICATE);
        for (int y = 0; y < band.height; ++y) {
            const uchar *ix = idx.ptr<uchar>(band.y + y);
            const cv::Vec3f *b = blurred.ptr<cv::Vec3f>(y);
            cv::Vec3f *o = img.ptr<cv::Vec3f>(band.y + y);
            for (int x = 0; x < img.cols; ++x)
                if (ix[x] == i)
                    o[x] = b[x];
        }
    }
}

} // namespace cpw
