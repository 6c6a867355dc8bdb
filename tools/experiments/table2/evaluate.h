/* Detection quality of one fused set of sources at one frame tick, with a
 * fixed denominator: the pedestrians in the ego's region of interest
 * (scene.h in_roi), the same for every method.
 *
 * - Oracle rule (the paper's IoU_s = max(IoU_e, IoU_h); detector/
 *   fusion_oracle.h): each source's detections are matched to its own
 *   camera's ground truth at IoU >= 0.5; a region-of-interest pedestrian is
 *   found if any fused source matched it. Precision counts a detection
 *   matched to any real pedestrian (in the region or not) as correct.
 * - Ground-plane fusion (detector/fusion_ground.h, fusion_eval.h): foot
 *   points on the ground, merged across sources, matched to the true foot
 *   points within the gate; pedestrians outside the region are "ignored"
 *   (a fused object on one is neither a hit nor a false alarm). */
#ifndef T2_EVALUATE_H
#define T2_EVALUATE_H

#include <cstdint>
#include <vector>

#include "box.h"
#include "camera.h"
#include "metrics.h"
#include "scene.h"

namespace t2 {

/* One source of a fusion: a camera's detections (null = no frame arrived)
 * and the camera the ground-plane fusion casts them with (null: the scene's
 * camera of the vehicle; an object list brings its own, object_share.h). */
struct Source {
    int vehicle = 0;
    const cpd::Detections *dets = nullptr;
    const cpd::Camera *camera = nullptr;
};

/* Per-method sums over ticks (and episodes). */
struct Acc {
    int64_t n_roi = 0;        /* the fixed denominator */
    int64_t tp = 0;           /* region pedestrians found (oracle) */
    int64_t tp_all = 0;       /* detections on any real pedestrian (oracle) */
    int64_t n_det = 0;        /* oracle detections (winners + false positives) */
    double iou_sum = 0;       /* IoU_s over region true positives */
    std::vector<cpd::ScoredHit> hits;   /* for AP50: region hits and false positives */
    int64_t g_tp = 0, g_det = 0;        /* ground-plane fusion hits, fused objects counted */
    void add(const Acc &o);
    double recall() const { return n_roi ? static_cast<double>(tp) / static_cast<double>(n_roi) : 0.0; }
};

/* A fused object on the ground (world frame), for selectors that learn
 * from what the previous cycles showed. */
struct FusedPoint {
    double x = 0, y = 0;
    float confidence = 0;
    int tick = 0;
};

/* Region pedestrians (bit = scenario index) that source s alone finds at
 * frame f under the oracle rule. */
uint64_t found_mask(const Scene &sc, int f, const Source &s);
/* True when vehicle v's view at frame f holds a region pedestrian that is
 * not ignored there: otherwise found_mask is 0 whatever it detects. */
bool has_roi_truth(const Scene &sc, int f, int v);
/* Region pedestrians at frame f (bit = scenario index). */
uint64_t roi_mask(const Scene &sc, int f);

/* Adds frame f fused from srcs (srcs[0] is the ego) to acc; fused, if not
 * null, gets the ground-plane fusion's objects. Returns 0 or a negative
 * cp_err_t. */
int eval_tick(const Scene &sc, int f, const Source *srcs, int n, Acc &acc, std::vector<FusedPoint> *fused);

} // namespace t2

#endif
