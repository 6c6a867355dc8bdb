/* Darknet YOLO and YOLOv8 output decoders (layouts in yolo_decode.h). */
#include "yolo_decode.h"

#include "cp_err.h"

namespace cpd {

namespace {

void push_candidate(float cx, float cy, float w, float h, float score, const InputMap &m,
                    Candidates &cand, int &added)
{
    Box nb;
    nb.x = cx - w / 2;
    nb.y = cy - h / 2;
    nb.w = w;
    nb.h = h;
    nb.score = score;
    nb.cls = 0;
    const Box fb = to_frame(nb, m);
    if (fb.w <= 0 || fb.h <= 0)
        return;
    if (cand.push(fb))
        ++added;
}

} // namespace

int decode_darknet(const cv::Mat &out, int b, int net_w, int net_h, const InputMap &m,
                   float score_thr, const ClassSet &persons, Candidates &cand)
{
    if (out.type() != CV_32F || b < 0)
        return CP_ERR_RANGE;
    int rows = 0, cols = 0;
    const float *base = nullptr;
    if (out.dims == 2 && b == 0) {
        rows = out.size[0];
        cols = out.size[1];
        base = out.ptr<float>(0);
    } else if (out.dims == 3 && b < out.size[0]) {
        rows = out.size[1];
        cols = out.size[2];
        base = out.ptr<float>(b);
    } else {
        return CP_ERR_RANGE;
    }
    const int nc = cols - 5;
    if (nc <= 0 || !out.isContinuous())
        return CP_ERR_RANGE;
    for (int i = 0; i < persons.n; ++i)
        if (persons.ids[i] >= nc)
            return CP_ERR_RANGE;
    int added = 0;
    for (int r = 0; r < rows; ++r) {
        const float *row = base + static_cast<std::ptrdiff_t>(r) * cols;
        float best = 0.0f;
        for (int i = 0; i < persons.n; ++i)
            if (row[5 + persons.ids[i]] > best)
                best = row[5 + persons.ids[i]];
        if (best < score_thr || best <= 0.0f)
            continue;
        push_candidate(row[0] * static_cast<float>(net_w), row[1] * static_cast<float>(net_h),
                       row[2] * static_cast<float>(net_w), row[3] * static_cast<float>(net_h),
                       best, m, cand, added);
    }
    return added;
}

int decode_yolov8(const cv::Mat &out, int b, const InputMap &m, float score_thr,
                  const ClassSet &persons, Candidates &cand)
{
    if (out.type() != CV_32F || out.dims != 3 || b < 0 || b >= out.size[0] || !out.isContinuous())
        return CP_ERR_RANGE;
    const int ch = out.size[1], n = out.size[2];
    const int nc = ch - 4;
    if (nc <= 0)
        return CP_ERR_RANGE;
    for (int i = 0; i < persons.n; ++i)
        if (persons.ids[i] >= nc)
            return CP_ERR_RANGE;
    const float *p = out.ptr<float>(b);
    int added = 0;
    for (int k = 0; k < n; ++k) {
        float best = 0.0f;
        for (int i = 0; i < persons.n; ++i) {
            const float s = p[static_cast<std::ptrdiff_t>(4 + persons.ids[i]) * n + k];
            if (s > best)
                best = s;
        }
        if (best < score_thr || best <= 0.0f)
            continue;
        push_candidate(p[k], p[n + k], p[2 * n + k], p[3 * n + k], best, m, cand, added);
    }
    return added;
}

} // namespace cpd
