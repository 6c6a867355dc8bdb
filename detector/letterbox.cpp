/* Letterbox, plain resize, and the inverse box map. */
#include "letterbox.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace cpd {

InputMap letterbox(const cv::Mat &src, int size, const cv::Scalar &pad_value, cv::Mat &dst)
{
    InputMap m;
    const float s = std::min(static_cast<float>(size) / static_cast<float>(src.cols),
                             static_cast<float>(size) / static_cast<float>(src.rows));
    const int nw = std::clamp(static_cast<int>(std::lround(static_cast<float>(src.cols) * s)), 1, size);
    const int nh = std::clamp(static_cast<int>(std::lround(static_cast<float>(src.rows) * s)), 1, size);
    const int px = (size - nw) / 2, py = (size - nh) / 2;
    m.sx = static_cast<float>(nw) / static_cast<float>(src.cols);
    m.sy = static_cast<float>(nh) / static_cast<float>(src.rows);
    m.pad_x = static_cast<float>(px);
    m.pad_y = static_cast<float>(py);
    m.clip_w = static_cast<float>(src.cols);
    m.clip_h = static_cast<float>(src.rows);
    dst.create(size, size, src.type());
    dst.setTo(pad_value);
    cv::Mat roi = dst(cv::Rect(px, py, nw, nh));
    cv::resize(src, roi, roi.size(), 0, 0, cv::INTER_LINEAR);
    return m;
}

InputMap stretch(const cv::Mat &src, int size, cv::Mat &dst)
{
    InputMap m;
    m.sx = static_cast<float>(size) / static_cast<float>(src.cols);
    m.sy = static_cast<float>(size) / static_cast<float>(src.rows);
    m.clip_w = static_cast<float>(src.cols);
    m.clip_h = static_cast<float>(src.rows);
    cv::resize(src, dst, cv::Size(size, size), 0, 0, cv::INTER_LINEAR);
    return m;
}

Box to_frame(const Box &b, const InputMap &m)
{
    Box o = b;
    o.x = (b.x - m.pad_x) / m.sx + m.off_x;
    o.y = (b.y - m.pad_y) / m.sy + m.off_y;
    o.w = b.w / m.sx;
    o.h = b.h / m.sy;
    return clip_box(o, m.clip_w, m.clip_h);
}

Box clip_box(const Box &b, float w, float h)
{
    Box o = b;
    const float x0 = std::clamp(b.x, 0.0f, w), y0 = std::clamp(b.y, 0.0f, h);
    const float x1 = std::clamp(b.x + b.w, 0.0f, w), y1 = std::clamp(b.y + b.h, 0.0f, h);
    o.x = x0;
    o.y = y0;
    o.w = x1 - x0;
    o.h = y1 - y0;
    return o;
}

} // namespace cpd
