/* Procedural asphalt / grass texture: periodic 1/f noise made in the
 * frequency domain (so the tile repeats without seams), with a mip chain so
 * distant ground samples a pre-averaged level instead of aliasing. Fixed
 * seed: every run and every camera sees the same road. */
#include "render.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace cpw {

std::shared_ptr<const GroundTextures> make_ground_textures()
{
    const int N = 1024;
    cv::RNG rng(0x5eedc0de);
    cv::Mat noise(N, N, CV_32F);
    rng.fill(noise, cv::RNG::NORMAL, 0, 1);
    cv::Mat spec;
    cv::dft(noise, spec, cv::DFT_COMPLEX_OUTPUT);
    for (int y = 0; y < N; ++y)
        for (int x = 0; x < N; ++x) {
            int fy = y <= N / 2 ? y : N - y, fx = x <= N / 2 ? x : N - x;
            double f = std::sqrt((double)fx * fx + (double)fy * fy);
            float g = f < 1 ? 0.0f : (float)std::pow(f, -0.9); /* pinkish noise */
            spec.at<cv::Vec2f>(y, x) *= g;
        }
    cv::Mat tex;
    cv::idft(spec, tex, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
    cv::Scalar mean, sd;
    cv::meanStdDev(tex, mean, sd);
    tex = (tex - mean[0]) / (4 * sd[0]) + 0.5; /* about 0..1 */
    auto t = std::make_shared<GroundTextures>();
    t->mips.push_back(tex);
    while (t->mips.back().rows > 1) {
        cv::Mat d;
        cv::resize(t->mips.back(), d, cv::Size(t->mips.back().cols / 2, t->mips.back().rows / 2), 0, 0,
                   cv::INTER_AREA);
        t->mips.push_back(d);
    }
    return t;
}

} // namespace cpw
