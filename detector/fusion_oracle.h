/* The paper's fusion rule, an ORACLE (Sarlak et al., section "Object
 * detection and fusion", eq. IoU_s = Max(IoU_e, IoU_h)): for every
 * ground-truth pedestrian, the best IoU among the ego's and the helpers'
 * detections, each measured in its own camera's image. It needs ground truth
 * to pick the winner, so it is reproduced for the paper's tables, not usable
 * on the road; fusion_ground.h is the real fusion.
 *
 * Definition used here: the pedestrians are the union, by ped_id, of the
 * non-ignored ground truth of every source. Per source, detections are
 * matched to that source's ground truth one-to-one (metrics.h); a pedestrian
 * is a true positive when any source matched it, with IoU_s the largest of
 * its matched IoUs; the detections are, per pedestrian, the winning one, plus
 * every source's false positives (so n_det = tp + fp). best_iou, if asked,
 * is max over sources of the raw best IoU (no threshold, no one-to-one). */
#ifndef CP_DETECT_FUSION_ORACLE_H
#define CP_DETECT_FUSION_ORACLE_H

#include <cstddef>

#include "box.h"
#include "metrics.h"

namespace cpd {

struct OracleSource {
    const Detections *dets = nullptr;
    const GtBox *gt = nullptr;   /* id = ped_id */
    std::size_t ng = 0;
};

struct OraclePed {
    int ped_id;
    float iou_s;      /* matched IoU (0 if no source matched it) */
    float best_iou;   /* raw max IoU over sources' detections */
    int source;       /* index of the winning source, -1 if none */
};

constexpr std::size_t kMaxOraclePeds = 4 * CP_MAX_PEDESTRIANS;

/* Evaluates one cycle and adds it to c. peds (capacity kMaxOraclePeds, may
 * be null) gets one row per pedestrian; *n_peds its count. Returns 0 or a
 * negative cp_err_t. */
int oracle_fuse(const OracleSource *src, int n, float iou_thr, Counts &c, OraclePed *peds,
                std::size_t *n_peds);

} // namespace cpd

#endif
