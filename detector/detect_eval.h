/* cp-detect's evaluation against the simulator's ground truth: one source's
 * frame (precision / recall counts), and one fusion cycle by both rules,
 * the paper's oracle rule and ground-plane fusion (fusion_oracle.h,
 * fusion_eval.h). Pure functions over decoded messages. */
#ifndef CP_DETECT_DETECT_EVAL_H
#define CP_DETECT_DETECT_EVAL_H

#include <cstddef>

#include "cp_ground_truth_t.h"
#include "fusion_ground.h"
#include "metrics.h"
#include "model.h"

namespace cpd {

/* Ground truth of one camera frame as image boxes: pedestrians in view;
 * those less visible than min_visible are ignored. out holds
 * CP_MAX_PEDESTRIANS. Returns the count. */
std::size_t gt_boxes(const cp_ground_truth_t &g, double min_visible, GtBox *out);

/* Adds one frame's detections against its truth to c. */
void eval_frame(const cp_ground_truth_t &g, const Detections &dets, double min_visible, float iou, Counts &c);

/* One frame taking part in a fusion cycle; gt null when its truth is
 * unknown (it is then left out of the oracle rule). Entry 0 is the ego's. */
struct FusionFrame {
    const Detections *dets;
    const cp_ground_truth_t *gt;
};

/* Adds one fusion cycle of n frames (1..kMaxSources, frames[0] the ego's,
 * with its truth) to the oracle rule's counts and the ground-plane fusion's
 * (fused against every in-view pedestrian, ignored when at most
 * min_visible visible in every frame). */
void eval_fusion(const FusionFrame *frames, int n, const FusedList &fused, double min_visible, float iou,
                 double fused_gate_m, Counts &oracle, Counts &fused_counts, long long *fused_n_iou);

} // namespace cpd

#endif
