/* Detection metrics against ground truth, shared by cp-eval and cp-detect.
 *
 * Matching (per image): detections in descending score order; each takes the
 * unmatched, non-ignored ground-truth box it overlaps best if that IoU >=
 * iou_thr (a true positive); otherwise, if it overlaps an ignored box
 * (iscrowd / ignore / barely visible) by >= iou_thr, it is ignored (neither
 * hit nor false alarm); otherwise it is a false positive. Ignored ground
 * truth never counts as a miss. This is the COCO evaluation's rule for crowd
 * regions with a single IoU threshold.
 *
 * AP50 is VOC's all-point average precision (VOC 2010+ devkit): precision
 * made monotone from the right, summed over every recall step. */
#ifndef CP_DETECT_METRICS_H
#define CP_DETECT_METRICS_H

#include <cstddef>
#include <cstdint>
#include <vector>

#include "box.h"

namespace cpd {

struct GtBox {
    Box box;
    bool ignore = false;
    int id = 0;          /* pedestrian / annotation id */
};

enum : std::int8_t { kDetFp = 0, kDetTp = 1, kDetIgnored = -1 };

/* Matches one image. det_state[i] gets kDetTp/kDetFp/kDetIgnored (in the
 * order of dets, which need not be sorted); gt_iou[j] the IoU of GT j's match
 * (0 when missed or ignored); gt_det[j] the index of its match or -1. Scratch
 * is internal and fixed: at most kMaxCandidates dets, CP_MAX_PEDESTRIANS*4 GT
 * boxes; returns CP_ERR_FULL beyond. */
int match_image(const Box *dets, std::size_t nd, const GtBox *gt, std::size_t ng, float iou_thr,
                std::int8_t *det_state, float *gt_iou, int *gt_det);

/* Running counts (fixed size; the daemon keeps one per source). */
struct Counts {
    long long n_frames = 0, n_gt = 0, n_det = 0, tp = 0, n_ignored_det = 0;
    double iou_sum = 0;           /* over true positives */

    double precision() const { return n_det ? static_cast<double>(tp) / static_cast<double>(n_det) : 0.0; }
    double recall() const { return n_gt ? static_cast<double>(tp) / static_cast<double>(n_gt) : 0.0; }
    double f1() const
    {
        const double p = precision(), r = recall();
        return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
    }
    double mean_iou() const { return tp ? iou_sum / static_cast<double>(tp) : 0.0; }
};

/* Matches one image and adds it to c (detections with score < score_thr are
 * left out). Returns 0 or a negative cp_err_t. */
int count_image(const Box *dets, std::size_t nd, const GtBox *gt, std::size_t ng, float iou_thr,
                float score_thr, Counts &c);

/* One scored detection of a whole data set, for the PR curve. */
struct ScoredHit {
    float score;
    bool tp;
};

/* VOC all-point AP from every non-ignored detection of a data set and the
 * number of non-ignored ground-truth boxes. Sorts hits. recall/precision, if
 * given, get the curve (one point per detection, in score order). */
double ap_all_point(std::vector<ScoredHit> &hits, long long n_gt, std::vector<double> *recall = nullptr,
                    std::vector<double> *precision = nullptr);

} // namespace cpd

#endif
