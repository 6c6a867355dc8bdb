/* Tiled inference for small, distant pedestrians: a grid of
 * overlapping tiles over a region of interest of the frame (the whole frame,
 * or e.g. the band around the horizon where distant pedestrians stand), each
 * tile fed to the network at full input size, so a tile smaller than the
 * frame magnifies what it holds. Optionally the whole frame as well, so
 * pedestrians larger than a tile are still found whole. The detections of
 * all tiles go through one NMS (nms.h). */
#ifndef CP_DETECT_TILING_H
#define CP_DETECT_TILING_H

#include <opencv2/core.hpp>

namespace cpd {

constexpr int kMaxTiles = 16;   /* tiles per frame, the full-frame pass included */

struct TileSpec {
    int rows = 1, cols = 1;     /* grid over the ROI; 1x1 = the ROI itself */
    float overlap = 0.2f;       /* fraction of a tile shared with its neighbour */
    bool full = true;           /* also run the whole frame (when the grid is not the frame) */
    float roi_x0 = 0.0f, roi_y0 = 0.0f, roi_x1 = 1.0f, roi_y1 = 1.0f; /* fractions of the frame */
};

/* Writes the tiles of a w x h frame into out (capacity kMaxTiles), the full
 * frame first when it is one of them. Returns the count, or CP_ERR_ARG for a
 * spec that is out of range (empty ROI, grid too large, overlap >= 1). */
int make_tiles(int w, int h, const TileSpec &spec, cv::Rect out[kMaxTiles]);

} // namespace cpd

#endif
