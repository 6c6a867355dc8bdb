/* Decoder of the TensorFlow Object Detection API SSD output as OpenCV's
 * DetectionOutput layer gives it: [1, 1, K, 7] rows of (image, class, score,
 * x1, y1, x2, y2), corners normalised to the network input, already after the
 * model's own NMS. */
#ifndef CP_DETECT_SSD_DECODE_H
#define CP_DETECT_SSD_DECODE_H

#include <opencv2/core.hpp>

#include "box.h"
#include "classes.h"
#include "letterbox.h"

namespace cpd {

/* Appends the rows of image b whose class is a person class and whose score
 * passes score_thr, mapped to frame pixels. net_size: network input side.
 * Returns candidates added, or CP_ERR_RANGE for a tensor of the wrong shape. */
int decode_ssd(const cv::Mat &out, int b, int net_size, const InputMap &m, float score_thr,
               const ClassSet &persons, Candidates &cand);

} // namespace cpd

#endif
