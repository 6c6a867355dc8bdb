/* Preprocessing geometry: letterbox (keep aspect ratio, pad to a square
 * network input, the YOLO convention) or a plain resize (the SSD convention),
 * and the inverse map of boxes from network pixels back to the frame, which
 * also carries a tile's offset in the frame and the frame size to clip to. */
#ifndef CP_DETECT_LETTERBOX_H
#define CP_DETECT_LETTERBOX_H

#include <opencv2/core.hpp>

#include "box.h"

namespace cpd {

/* frame = (net - pad) / s + off, then clipped to [0,clip_w) x [0,clip_h). */
struct InputMap {
    float sx = 1.0f, sy = 1.0f;
    float pad_x = 0.0f, pad_y = 0.0f;
    float off_x = 0.0f, off_y = 0.0f;
    float clip_w = 0.0f, clip_h = 0.0f;
};

/* Resizes src into dst (size x size, src's type) keeping the aspect, the rest
 * filled with pad_value. off = 0 and clip = src size; callers that pass a
 * tile set off and clip to the tile's place in the frame. */
InputMap letterbox(const cv::Mat &src, int size, const cv::Scalar &pad_value, cv::Mat &dst);

/* Plain resize of src to size x size (aspect not kept). */
InputMap stretch(const cv::Mat &src, int size, cv::Mat &dst);

/* Box in network pixels -> box in frame pixels, clipped (may be empty). */
Box to_frame(const Box &net_box, const InputMap &m);

/* Clips b to [0,w) x [0,h); the result may be empty (w or h 0). */
Box clip_box(const Box &b, float w, float h);

} // namespace cpd

#endif
