/* Decoders of the two YOLO output layouts, free functions testable on
 * synthetic tensors:
 *  - Darknet YOLO through OpenCV's importer: one Mat per YOLO layer, rows of
 *    cx, cy, w, h (fractions of the network input), objectness, then per-class
 *    scores already multiplied by objectness (and zeroed below 0.2 by OpenCV).
 *    Shape [rows, 5+nc] for one image, [batch, rows, 5+nc] for a batch.
 *  - YOLOv8 export: [batch, 4+nc, N], columns of cx, cy, w, h (network
 *    pixels) and nc sigmoid class scores, no objectness.
 * A candidate's score is the best score among the person classes. Boxes are
 * mapped to frame pixels and clipped before NMS (a box clipped to nothing is
 * dropped). */
#ifndef CP_DETECT_YOLO_DECODE_H
#define CP_DETECT_YOLO_DECODE_H

#include <opencv2/core.hpp>

#include "box.h"
#include "classes.h"
#include "letterbox.h"

namespace cpd {

/* Appends candidates of image b of out (one Darknet YOLO layer) to cand.
 * net_w/net_h: network input size. Returns candidates added, or CP_ERR_RANGE
 * for a tensor of the wrong shape. */
int decode_darknet(const cv::Mat &out, int b, int net_w, int net_h, const InputMap &m,
                   float score_thr, const ClassSet &persons, Candidates &cand);

/* Appends candidates of image b of a YOLOv8 output [B, 4+nc, N]. Returns
 * candidates added, or CP_ERR_RANGE for a tensor of the wrong shape. */
int decode_yolov8(const cv::Mat &out, int b, const InputMap &m, float score_thr,
                  const ClassSet &persons, Candidates &cand);

} // namespace cpd

#endif
