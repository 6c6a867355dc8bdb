/* IoU of axis-aligned boxes. */
#include "box.h"

#include <algorithm>

namespace cpd {

float iou(const Box &a, const Box &b)
{
    const float x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
    const float x1 = std::min(a.x + a.w, b.x + b.w), y1 = std::min(a.y + a.h, b.y + b.h);
    const float iw = x1 - x0, ih = y1 - y0;
    if (iw <= 0 || ih <= 0)
        return 0.0f;
    const float inter = iw * ih;
    const float uni = a.w * a.h + b.w * b.h - inter;
    return uni > 0 ? inter / uni : 0.0f;
}

} // namespace cpd
