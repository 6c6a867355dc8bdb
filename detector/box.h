/* Boxes and fixed-capacity detection lists shared by every stage of the
 * detector (decode, NMS, tiling, fusion, metrics). Boxes are axis-aligned,
 * x/y the top-left corner, in pixels of the image they were found in. */
#ifndef CP_DETECT_BOX_H
#define CP_DETECT_BOX_H

#include <array>
#include <cstddef>

#include "cp_limits.h"

namespace cpd {

struct Box {
    float x = 0, y = 0, w = 0, h = 0;
    float score = 0;
    int cls = 0;
};

/* Intersection over union of two boxes; 0 for empty boxes. */
float iou(const Box &a, const Box &b);

/* A list with a compile-time capacity: push refuses (and counts) overflow
 * instead of growing, so no stage allocates per frame. */
template <std::size_t N>
struct BoxList {
    std::array<Box, N> v{};
    std::size_t n = 0;
    std::size_t overflow = 0;   /* boxes refused because the list was full */

    bool push(const Box &b)
    {
        if (n >= N) {
            ++overflow;
            return false;
        }
        v[n++] = b;
        return true;
    }
    void clear() { n = 0; overflow = 0; }
    const Box &operator[](std::size_t i) const { return v[i]; }
    Box &operator[](std::size_t i) { return v[i]; }
};

/* Candidates before NMS: a frame's raw decoder output can be large (YOLO at
 * 416 has 2535 rows), so the pre-NMS list is bigger than the output. */
constexpr std::size_t kMaxCandidates = 4096;
constexpr std::size_t kMaxDetections = CP_MAX_DETECTIONS;

using Candidates = BoxList<kMaxCandidates>;
using Detections = BoxList<kMaxDetections>;

/* Per-stage wall time of one detection call, milliseconds (monotonic). */
struct StageTimes {
    double pre_ms = 0, forward_ms = 0, post_ms = 0;
};

} // namespace cpd

#endif
