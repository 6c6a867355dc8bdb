/* Motion blur from the camera's speed with the paper's formula (its eq. for
 * f2, after Xiao et al. 2021 / Cortes-Gallardo et al. 2018):
 *   b = v T [f cos(phi) - Q S sin(phi)] / (v T Q sin(phi) + z Q)   (pixels)
 * The paper uses phi = 0, where b = v T f / (z Q): linear in speed and
 * inversely proportional to depth. The renderer applies that phi = 0 case per
 * pixel, with z from the depth buffer, as a horizontal box kernel (the motion
 * taken parallel to the image plane, as the paper does): near road texture
 * smears, the sky does not. Lengths are quantised to a small set (exact up to
 * 8 px, then steps of 2 to 8 px), applied per pixel from row prefix sums. */
#include "effects.h"

#include <algorithm>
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
    /* Per row: prefix sums of the row extended by kMaxBlurPx replicated
     * pixels on each side, then every pixel is the mean over its own window
     * (cv::blur's anchor: L / 2 pixels before, L - 1 - L / 2 after). One pass,
     * whatever the mix of lengths in the row. */
    const int W = img.cols, pad = kMaxBlurPx;
    scratch.create(1, (W + 2 * pad + 1) * 3, CV_64F);
    double *P = scratch.ptr<double>(0);
    std::array<int, 4 * kMaxBlurPx + 1> lut; /* quarter-pixel length -> applied length */
    for (size_t q = 0; q < lut.size(); ++q)
        lut[q] = blur_quantise(((double)q + 0.5) / 4.0); /* bin centre */
    for (int y = 0; y < img.rows; ++y) {
        cv::Vec3f *row = img.ptr<cv::Vec3f>(y);
        const float *z = zbuf.ptr<float>(y);
        bool any = false;
        for (int x = 0; x < W && !any; ++x)
            any = std::isfinite(z[x]) && z[x] > 0 && k / z[x] >= 1.5;
        if (!any)
            continue;
        P[0] = P[1] = P[2] = 0;
        for (int j = 0; j < W + 2 * pad; ++j) {
            const cv::Vec3f &c = row[std::clamp(j - pad, 0, W - 1)];
            for (int ch = 0; ch < 3; ++ch)
                P[(j + 1) * 3 + ch] = P[j * 3 + ch] + c[ch];
        }
        for (int x = 0; x < W; ++x) {
            double len = std::isfinite(z[x]) && z[x] > 0 ? k / z[x] : 0.0;
            int L = lut[(size_t)std::min(4.0 * kMaxBlurPx, std::max(0.0, len * 4.0))];
            if (L <= 1)
                continue;
            int a = x - L / 2 + pad; /* first pixel of the window, extended index */
            for (int ch = 0; ch < 3; ++ch)
                row[x][ch] = (float)((P[(a + L) * 3 + ch] - P[a * 3 + ch]) / L);
        }
    }
}

} // namespace cpw
