/* Evaluation of the ground-plane fusion against ground-truth world
 * positions: fused objects in descending confidence each take the nearest
 * unmatched, non-ignored pedestrian within gate_m on the ground (a hit);
 * one within gate_m of an ignored pedestrian only is neither hit nor false
 * alarm; the rest are false alarms. */
#ifndef CP_DETECT_FUSION_EVAL_H
#define CP_DETECT_FUSION_EVAL_H

#include <cstddef>

#include "fusion_ground.h"
#include "metrics.h"

namespace cpd {

struct WorldPed {
    int ped_id = 0;
    double x = 0, y = 0;        /* world foot point (m) */
    bool ignore = false;
    bool has_ego_box = false;   /* the pedestrian has a box in the ego image */
    Box ego_box;
};

/* Adds one cycle to c; c.iou_sum gets, per hit with an ego box and an
 * in-image re-projection, the IoU of the re-projected box, and *n_iou counts
 * those (so mean IoU = c.iou_sum / *n_iou). */
int eval_fused(const FusedList &fused, const WorldPed *peds, std::size_t n, double gate_m, Counts &c,
               long long *n_iou);

} // namespace cpd

#endif
