/* Greedy class-agnostic non-maximum suppression (the usual detector
 * post-process, as in OpenCV samples/dnn/object_detection.cpp): keep the
 * best-scoring box, drop every other box overlapping it by more than iou_thr,
 * repeat. Persons are one class, so no per-class grouping. */
#ifndef CP_DETECT_NMS_H
#define CP_DETECT_NMS_H

#include "box.h"

namespace cpd {

/* Sorts cand by score (in place) and writes the survivors, best first, to
 * out (at most its capacity; the rest counted in out.overflow). */
void nms(Candidates &cand, float iou_thr, Detections &out);

} // namespace cpd

#endif
