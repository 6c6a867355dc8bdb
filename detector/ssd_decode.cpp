/* SSD DetectionOutput decoder (layout in ssd_decode.h). */
#include "ssd_decode.h"

#include <cmath>

#include "cp_err.h"

namespace cpd {

int decode_ssd(const cv::Mat &out, int b, int net_size, const InputMap &m, float score_thr,
               const ClassSet &persons, Candidates &cand)
{
    if (out.type() != CV_32F || out.dims != 4 || out.size[0] != 1 || out.size[1] != 1 ||
        out.size[3] != 7 || !out.isContinuous())
        return CP_ERR_RANGE;
    const int k = out.size[2];
    const float *p = out.ptr<float>(0);
    const float s = static_cast<float>(net_size);
    int added = 0;
    for (int r = 0; r < k; ++r) {
        const float *row = p + static_cast<std::ptrdiff_t>(r) * 7;
        if (static_cast<int>(row[0]) != b || !std::isfinite(row[2]))
            continue;
        if (!persons.has(static_cast<int>(std::lround(row[1]))) || row[2] < score_thr)
            continue;
        Box nb;
        nb.x = row[3] * s;
        nb.y = row[4] * s;
        nb.w = (row[5] - row[3]) * s;
        nb.h = (row[6] - row[4]) * s;
        nb.score = row[2];
        const Box fb = to_frame(nb, m);
        if (fb.w <= 0 || fb.h <= 0)
            continue;
        if (cand.push(fb))
            ++added;
    }
    return added;
}

} // namespace cpd
