/* cp-detect's engine, a library so tests drive it over
 * memq:// with no daemon: takes raw LCM payloads of CAM_<ego>,
 * HELPER_FRAME_<ego> and GT_<vehicle>, keeps only the newest pending frame
 * per source (a frame overwritten before it was detected is counted as
 * dropped, so memory is bounded whatever the arrival rate), and step() runs
 * the detector on pending frames, publishes DETECTIONS_<ego> per frame,
 * FUSED_<ego> per ego frame (ground-plane fusion with the latest detections
 * of each helper captured within fuse_max_age_ms of it, only helpers of the
 * ego's newest grant: grant_filter.h), and, when ground
 * truth is on the bus, EVAL_<ego> every eval_every ego frames: one report per
 * source vehicle, SOURCE_FUSED (fusion vs world positions) and SOURCE_ORACLE
 * (the paper's max-IoU rule). Every malformed input is counted and logged,
 * never fatal. Time comes in as arguments. */
#ifndef CP_DETECT_NODE_H
#define CP_DETECT_NODE_H

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm.h>
#include <opencv2/core.hpp>

#include "box.h"
#include "camera.h"
#include "cp_time.h"
#include "detect_config.h"
#include "detect_events.h"
#include "fusion_ground.h"
#include "grant_filter.h"
#include "gt_store.h"
#include "metrics.h"
#include "model.h"

namespace cpd {

constexpr int kMaxSources = 1 + CP_MAX_HELPERS;   /* ego + helpers */
constexpr cp_mono_ns_t kSourceIdleNs = 5 * CP_NS_PER_S;  /* a helper silent this long may be replaced */

struct DetectStats {
    long long cam_msgs = 0, helper_msgs = 0, gt_msgs = 0;
    long long bad_msgs = 0;        /* truncated / malformed / wrong ego id */
    long long bad_jpeg = 0;        /* JPEG that does not decode */
    long long too_large = 0;       /* JPEG header unreadable or over the pixel cap (never decoded) */
    long long bad_camera = 0;      /* camera model unusable for fusion */
    long long dropped = 0;         /* pending frames replaced by a newer one */
    long long sources_full = 0;    /* frames of a helper beyond kMaxSources (all live) */
    long long sources_evicted = 0; /* helper sources silent kSourceIdleNs given to a new helper */
    long long gt_evicted = 0;      /* vehicles whose truth made room for another's */
    long long detect_fail = 0;
    long long frames_detected = 0;
    long long fused_cycles = 0;
    long long not_granted = 0;     /* helper frames left out of a fusion: not in the current grant */
    long long eval_no_gt = 0;      /* frames whose ground truth never came (source and fusion) */
    long long published = 0, publish_fail = 0;
    double max_wait_ms = 0;        /* arrival -> detection start, high-water mark */
    double max_latency_ms = 0;     /* arrival -> published, high-water mark */
};

class DetectNode {
public:
    DetectNode();
    ~DetectNode();
    DetectNode(const DetectNode &) = delete;
    DetectNode &operator=(const DetectNode &) = delete;

    /* Loads the model and sizes every buffer. lc may be null (nothing is
     * published; tests). Returns 0 or a negative cp_err_t with err set. */
    int init(const DetectConfig &cfg, int ego_id, lcm_t *lc, std::string &err);

    /* Raw payload handlers; now is the monotonic arrival time. */
    void on_camera(const void *buf, int len, cp_mono_ns_t now);
    void on_helper(const void *buf, int len, cp_mono_ns_t now);
    void on_gt(const void *buf, int len);
    /* EGO_CYCLE_<ego>: the grant whose helpers may be fused. */
    void on_cycle(const void *buf, int len, cp_mono_ns_t now);

    /* Detects pending frames (one forward batch: batch_max / tiles per frame,
     * 1..kMaxBatchFrames frames; sources in round-robin order) and publishes
     * the results. Returns frames processed (0: none pending). */
    int step(cp_mono_ns_t now);

    bool pending() const;
    const DetectStats &stats() const { return stats_; }
    int ego_id() const { return ego_id_; }
    /* Subscribes the three inputs on lc (raw lcm_subscribe). */
    int subscribe(std::string &err);

    /* Accumulated evaluation of a source (vehicle id, or SOURCE_FUSED /
     * SOURCE_ORACLE); null if none. For tests and the final log. */
    const Counts *eval_counts(int source_id) const;

private:
    struct Slot;
    struct Source;
    Source *source(int vehicle_id, bool create, cp_mono_ns_t now = 0);
    void accept_frame(int vehicle_id, bool helper, const void *jpeg, int jpeg_size, std::int64_t frame_id,
                      std::int64_t capture_utime, float missing, const void *camera_model, cp_mono_ns_t now);
    void publish_detections(const Source &s, const Slot &slot, const Detections &d, const StageTimes &t);
    void evaluate_source(Source &s);
    void fuse_and_evaluate(Source &ego, cp_mono_ns_t now);
    void publish_fused(const Source &ego, std::int64_t oldest, int n);
    void publish_eval();

    DetectConfig cfg_{};
    int ego_id_ = 0;
    lcm_t *lc_ = nullptr;
    Detector det_;
    FusionParams fusion_;
    std::vector<Slot> slots_;        /* kMaxSources pending frames */
    std::vector<Source> sources_;    /* kMaxSources */
    GtStore gt_;
    GrantFilter grant_;
    std::vector<std::uint8_t> enc_;  /* encode buffer for publishing */
    std::array<cv::Mat, kMaxBatchFrames> frames_;
    std::unique_ptr<FusedList> fused_;
    Counts fused_counts_, oracle_counts_;
    long long fused_n_iou_ = 0;
    long long ego_frames_ = 0;
    long long serve_count_ = 0;
    int frames_per_step_ = 1;
    long long seq_det_ = 0, seq_fused_ = 0, seq_eval_ = 0;
    DetectStats stats_;
};

} // namespace cpd

#endif
