/* Tile grid over a region of interest. Tile size t along one axis with n
 * tiles and overlap o over a span L: n*t - (n-1)*o*t = L, so
 * t = L / (n - (n-1)*o), and tile k starts at k*t*(1-o). */
#include "tiling.h"

#include <algorithm>
#include <cmath>

#include "cp_err.h"

namespace cpd {

namespace {

void axis(int span0, int span1, int n, float o, int k, int &start, int &len)
{
    const double L = span1 - span0;
    const double t = L / (n - (n - 1) * static_cast<double>(o));
    start = span0 + static_cast<int>(std::lround(k * t * (1.0 - o)));
    len = static_cast<int>(std::lround(t));
    if (start + len > span1)
        len = span1 - start;
}

} // namespace

int make_tiles(int w, int h, const TileSpec &s, cv::Rect out[kMaxTiles])
{
    if (w <= 0 || h <= 0 || s.rows < 1 || s.cols < 1 || s.overlap < 0.0f || s.overlap >= 1.0f ||
        !(s.roi_x0 >= 0.0f && s.roi_x0 < s.roi_x1 && s.roi_x1 <= 1.0f) ||
        !(s.roi_y0 >= 0.0f && s.roi_y0 < s.roi_y1 && s.roi_y1 <= 1.0f))
        return CP_ERR_ARG;
    const int x0 = static_cast<int>(std::lround(s.roi_x0 * static_cast<float>(w)));
    const int x1 = static_cast<int>(std::lround(s.roi_x1 * static_cast<float>(w)));
    const int y0 = static_cast<int>(std::lround(s.roi_y0 * static_cast<float>(h)));
    const int y1 = static_cast<int>(std::lround(s.roi_y1 * static_cast<float>(h)));
    const bool grid_is_frame = s.rows == 1 && s.cols == 1 && x0 == 0 && y0 == 0 && x1 == w && y1 == h;
    const int n_full = (s.full && !grid_is_frame) ? 1 : 0;
    if (s.rows * s.cols + n_full > kMaxTiles || x1 - x0 < s.cols || y1 - y0 < s.rows)
        return CP_ERR_ARG;
    int n = 0;
    if (n_full)
        out[n++] = cv::Rect(0, 0, w, h);
    for (int r = 0; r < s.rows; ++r)
        for (int c = 0; c < s.cols; ++c) {
            int tx, tw, ty, th;
            axis(x0, x1, s.cols, s.overlap, c, tx, tw);
            axis(y0, y1, s.rows, s.overlap, r, ty, th);
            out[n++] = cv::Rect(tx, ty, std::max(1, tw), std::max(1, th));
        }
    return n;
}

} // namespace cpd
