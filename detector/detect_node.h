/* cp-detect's engine, a library so tests drive it over
 * memq:// with no daemon: takes raw LCM payloads of CAM_<ego>,
 * HELPER_FRAME_<ego> and GT_<vehicle>, keeps only the newest pending frame
 * per source (a frame overwritten before it was detected is counted as
 * dropped, per source, so memory is bounded whatever the arrival rate), and
 * step() runs the detector on pending frames and publishes DETECTIONS_<ego>
 * per frame and FUSED_<ego> per detected frame, ego or helper: ground-plane
 * fusion of every source's newest detections, each moved to the output time
 * at its track's velocity (ground_track.h), sources older than
 * fuse_max_age_ms flagged stale and left out, helpers outside the ego's
 * newest grant left out (grant_filter.h). With band set, each frame goes
 * through its camera's horizon band (band_place.h) and every full_every-th
 * frame of a source through the whole frame instead. When ground truth is on
 * the bus it evaluates per ego frame (fusion compensated to the ego frame's
 * capture) and publishes EVAL_<ego> every eval_every ego frames: one report
 * per source vehicle, SOURCE_FUSED (fusion vs world positions) and
 * SOURCE_ORACLE (the paper's max-IoU rule). With publish_objects set, each
 * detected frame of the vehicle's own camera also goes out as an object list
 * on OBJECTS_<id>, referenced to the camera (detect_lists.h); own_max_hz
 * bounds the rate its own frames are taken at. Object lists the ego's OBU
 * took from the air (HELPER_OBJECTS_<ego>) are sources of their own: checked
 * (objl_check, addressed to this ego under a grant), their points fused as
 * given (no detector run) with a FUSED output per list, their boxes
 * evaluated as a helper frame's detections (docs/object_lists.md). Every
 * malformed input is counted and logged, never fatal. Time comes in as
 * arguments. */
#ifndef CP_DETECT_NODE_H
#define CP_DETECT_NODE_H

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm.h>
#include <opencv2/core.hpp>

#include "band_detect.h"
#include "box.h"
#include "camera.h"
#include "cp_limits.h"
#include "cp_seq.h"
#include "cp_time.h"
#include "detect_config.h"
#include "detect_events.h"
#include "fusion_ground.h"
#include "detect_msgs.h"
#include "ground_track.h"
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
    long long band_frames = 0, full_frames = 0;   /* band mode: which pass each frame took */
    long long fused_cycles = 0;    /* evaluated fusions (per ego frame) */
    long long fused_outputs = 0;   /* FUSED outputs (per detected frame) */
    long long fuse_no_ego = 0;     /* outputs skipped: no usable ego camera yet */
    long long stale_inputs = 0;    /* sources flagged stale in outputs (summed over outputs) */
    long long late_outputs = 0;    /* outputs more than deadline_ms after their frame's capture */
    double max_output_age_ms = 0;  /* output time - its frame's capture, high-water mark */
    long long not_granted = 0;     /* helper frames left out of an evaluated fusion: not in the current grant */
    long long eval_no_gt = 0;      /* frames whose ground truth never came (source and fusion) */
    long long published = 0, publish_fail = 0;
    /* Messages the bus lost before they reached cp-detect: gaps in each
     * publisher's sequence numbers (cp_seq.h). A number going back is a
     * restart of its publisher, counted apart. */
    long long cam_lost = 0, helper_lost = 0, gt_lost = 0, cycle_lost = 0, seq_restarts = 0;
    /* Object lists: the own perception published on OBJECTS_<id>, own
     * frames skipped by own_max_hz; lists heard on HELPER_OBJECTS_<ego>,
     * fused, refused (malformed, failing objl_check or not for this ego
     * under a grant), older than their source's newest, from a helper
     * outside the grant (fused_granted_only: taken but not fused). */
    long long own_lists = 0, own_skipped = 0;
    long long lists_msgs = 0, lists_used = 0, lists_bad = 0, lists_old = 0, lists_not_granted = 0;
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
    /* HELPER_OBJECTS_<ego>: a helper's object list (full LCM encoding of
     * cp_object_list_t), fused at once when it passes the checks. */
    void on_helper_objects(const void *buf, int len, cp_mono_ns_t now);

    /* Detects pending frames (one forward batch: batch_max / tiles per frame,
     * 1..kMaxBatchFrames frames; sources in round-robin order) and publishes
     * the results. Returns frames processed (0: none pending). */
    int step(cp_mono_ns_t now);

    bool pending() const;
    const DetectStats &stats() const { return stats_; }
    const DetectConfig &config() const { return cfg_; }
    /* The wall clock FUSED outputs are stamped and compensated with
     * (default cp_wall_now); tests inject a fake one. */
    void set_wall_clock(cp_wall_us_t (*now)()) { wall_now_ = now; }
    int ego_id() const { return ego_id_; }
    /* Subscribes the inputs on lc (raw lcm_subscribe). */
    int subscribe(std::string &err);

    /* Accumulated evaluation of a source (vehicle id, or SOURCE_FUSED /
     * SOURCE_ORACLE); null if none. For tests and the final log. */
    const Counts *eval_counts(int source_id) const;

    /* Frames detected and dropped (replaced while pending) per source, for
     * the counters' log: fills up to max entries, returns how many. */
    int source_counts(int *ids, long long *detected, long long *dropped, int max) const;

    /* The newest fusion output (FUSED_<ego>) and its inputs, for tests. */
    const FusedList &last_fused() const { return *out_fused_; }

private:
    struct Slot;
    struct Source;
    Source *source(int vehicle_id, bool create, cp_mono_ns_t now = 0);
    /* source(vehicle_id, true, now), counting and warning (once) when every
     * source is taken; what: "frames" or "lists", for the warning. */
    Source *take_source(int vehicle_id, cp_mono_ns_t now, const char *what);
    bool accept_frame(int vehicle_id, bool helper, const void *jpeg, int jpeg_size, std::int64_t frame_id,
                      std::int64_t capture_utime, float missing, const void *camera_model, cp_mono_ns_t now);
    void publish_detections(const Source &s, const Slot &slot, const Detections &d, const StageTimes &t);
    void evaluate_source(Source &s);
    void fuse_and_evaluate(Source &ego, cp_mono_ns_t now);
    int fusion_inputs(std::int64_t t_ref_us, bool by_output_age, std::array<FusionInput, kMaxSources> &in,
                      std::array<const Source *, kMaxSources> &used, std::array<FusedInput, kMaxSources> *known,
                      int *n_known, cp_mono_ns_t now);
    void fuse_and_publish(const Source &trigger, std::int64_t t_out_us, cp_mono_ns_t now);
    void publish_eval();
    int detect_one_band(int slot_index, Detections &d, StageTimes &t, std::string &err);
    void track_source(Source &s);
    void publish_own_list(const Source &s);
    void bad_list(const char *why, int src_id, int dst_id);

    DetectConfig cfg_{};
    int ego_id_ = 0;
    lcm_t *lc_ = nullptr;
    Detector det_;                   /* tiled / batched path (band off) */
    bool band_mode_ = false;
    ModelSpec spec_;
    DetectorParams dparams_;
    std::unique_ptr<BandDetector> band_, whole_;   /* band mode: the horizon band, the whole frame */
    cv::Size band_frame_;            /* the frame size they are sized for */
    FusionParams fusion_;
    TrackParams track_;
    std::vector<Slot> slots_;        /* kMaxSources pending frames */
    std::vector<Source> sources_;    /* kMaxSources */
    GtStore gt_;
    GrantFilter grant_;
    cp_seq_track_t cam_seq_{}, helper_seq_{}, cycle_seq_{};
    std::array<cp_seq_track_t, CP_MAX_VEHICLES> gt_seq_{};   /* by vehicle id; others untracked */
    long long bus_gaps_ = 0;   /* gaps warned about, to rate-limit the warnings */
    bool own_taken_ = false;           /* an own frame was accepted (own_max_hz) */
    cp_mono_ns_t own_taken_ns_ = 0;    /* its arrival */
    void note_seq(cp_seq_track_t &t, long long &lost, const char *channel, int id, std::int64_t seq);
    cp_wall_us_t (*wall_now_)() = cp_wall_now;
    std::vector<std::uint8_t> enc_;  /* encode buffer for publishing */
    std::array<cv::Mat, kMaxBatchFrames> frames_;
    std::unique_ptr<FusedList> fused_;      /* evaluation, per ego frame */
    std::unique_ptr<FusedList> out_fused_;  /* the published output */
    Detections no_dets_;             /* a stale ego's input: its camera only */
    Counts fused_counts_, oracle_counts_;
    long long fused_n_iou_ = 0;
    long long ego_frames_ = 0;
    long long serve_count_ = 0;
    int frames_per_step_ = 1;
    long long seq_det_ = 0, seq_fused_ = 0, seq_eval_ = 0, seq_objects_ = 0;
    DetectStats stats_;
};

} // namespace cpd

#endif
