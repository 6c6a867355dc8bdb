/* Greedy NMS over a fixed-capacity candidate list; a keep flag per
 * candidate lives in the list itself (score set to -1), so no allocation. */
#include "nms.h"

#include <algorithm>

namespace cpd {

void nms(Candidates &cand, float iou_thr, Detections &out)
{
    out.clear();
    std::sort(cand.v.begin(), cand.v.begin() + static_cast<std::ptrdiff_t>(cand.n),
              [](const Box &a, const Box &b) { return a.score > b.score; });
    for (std::size_t i = 0; i < cand.n; ++i) {
        if (cand.v[i].score < 0)
            continue;
        if (!out.push(cand.v[i]))
            continue;
        for (std::size_t j = i + 1; j < cand.n; ++j)
            if (cand.v[j].score >= 0 && iou(cand.v[i], cand.v[j]) > iou_thr)
                cand.v[j].score = -1.0f;
    }
}

} // namespace cpd
